// Placeholder so the package builds before the library part lands; replaced by it.
namespace e2map { int e2map_core_placeholder() { return 0; } }
