#include <e2map_core/e2map.hpp>
