#include <e2map_core/event_update.hpp>
