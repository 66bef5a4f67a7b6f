#include <e2map_core/emotion_field.hpp>
