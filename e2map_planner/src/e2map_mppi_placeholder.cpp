// Placeholder so the package builds before the mppi part lands; replaced by it.
namespace e2map { int e2map_mppi_placeholder() { return 0; } }
