// Placeholder so the package builds before the costmap part lands; replaced by it.
namespace e2map { int e2map_costmap_placeholder() { return 0; } }
