// TEMPORARY: replaced by the implementation of `shadebench sweep`.
#include <cstdio>
#include "commands.hpp"
int sb::cmd_sweep(int, char **) {
    std::fputs("shadebench sweep: not built yet\n", stderr);
    return 1;
}
