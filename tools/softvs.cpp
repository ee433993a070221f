// softvs — the command line.
//
//   softvs render SCENE.json|MODEL.gltf|MODEL.glb -o OUT.png|.exr|.tif|.jpg [options]
//   softvs info SCENE [options]          what will be drawn, and how
//   softvs programs                      each program with its In, Globals and Out
//   softvs tradeoff SCENE [options]      time each knob configuration and measure its error
//
// Exit codes: 0 success, 1 rendering failed, 2 usage or bad input (tools/cli_main.cpp).
#include "tools/cli_main.hpp"

int main(int argc, char** argv) { return softvs::cli::main(argc, argv); }
