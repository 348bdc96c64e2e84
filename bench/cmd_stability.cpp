// TEMPORARY: replaced by the implementation of `shadebench stability`.
#include <cstdio>
#include "commands.hpp"
int sb::cmd_stability(int, char **) {
    std::fputs("shadebench stability: not built yet\n", stderr);
    return 1;
}
