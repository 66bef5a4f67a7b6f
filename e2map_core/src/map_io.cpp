#include <e2map_core/map_io.hpp>
