// The smbc command line: argv in, exit code out (0 done, 1 runtime failure, 2 bad input, 128 + the
// signal when interrupted); errors print one line on stderr, "smbc: error: ...".
#pragma once

namespace smbc::apps {

int run_cli(int argc, char** argv);

}  // namespace smbc::apps
