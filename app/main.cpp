// groove: design grooves on a friction surface for a target static friction.
//
//   groove theory --pext 0.003 --phi 0.5 --depth 0.5          reduced model, closed form
//   groove theory --simulate --out reduced.h5 --json          1D reduced dynamics
//   groove mesh --nx 3 --phi 0.5 --depth 0.5 --dx 0.0625 --out block.msh
//
// Every subcommand takes --config FILE.toml (flags override it) and --json.
#include "command.hpp"

int main(int argc, char** argv) { return groove::app::runGroove(argc, argv); }
