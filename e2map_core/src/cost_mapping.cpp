#include <e2map_core/cost_mapping.hpp>
