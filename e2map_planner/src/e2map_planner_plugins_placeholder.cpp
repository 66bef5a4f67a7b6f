// Placeholder so the package builds before the navigation part lands; replaced by it.
namespace e2map { int e2map_planner_plugins_placeholder() { return 0; } }
