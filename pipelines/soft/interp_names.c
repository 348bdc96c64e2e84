#include <string.h>

#include "../scene.h"

static const char *const kNames[SB_INTERP_COUNT] = {"gouraud", "phong", "ea", "ea-direct",
                                                    "phong-f64"};

const char *sb_interp_name(sb_interp interp) {
    return (unsigned)interp < SB_INTERP_COUNT ? kNames[interp] : "?";
}

sb_interp sb_interp_from_name(const char *name) {
    for (int i = 0; i < SB_INTERP_COUNT; ++i)
        if (!strcmp(name, kNames[i])) return (sb_interp)i;
    return SB_INTERP_COUNT;
}
