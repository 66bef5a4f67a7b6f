// Placeholder so the package builds before the grid_planners part lands; replaced by it.
namespace e2map { int e2map_dstar_placeholder() { return 0; } }
