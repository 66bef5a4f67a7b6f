#include <e2map_core/npy.hpp>
