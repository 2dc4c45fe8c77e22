// zrak-terrain: the terrain demo in a window (or --headless); see demos/common/app.h.
#include "demos/common/app.h"

int main(int argc, char** argv) { return zrak::demo::run_demo_app(argc, argv, "terrain"); }
