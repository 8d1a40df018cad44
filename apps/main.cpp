// smbc: the command line (cli.hpp).
#include "cli.hpp"

int main(int argc, char** argv) { return smbc::apps::run_cli(argc, argv); }
