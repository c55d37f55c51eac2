/* Prints the kernel arrays rotor_fmu/fmu/sources/c81_section.c makes of a C81 file (%.17g, one value a
 * line: kind, n_alpha, n_mach, alpha_rad..., mach..., cl..., cd...), or "error MESSAGE"; for
 * tests/test_fmu_native.py, which compares them with the Python engine's. */
#include <stdio.h>

#include "c81_section.h"

int main(int argc, char **argv) {
    if (argc != 2) return 64;
    rf_c81 t;
    char error[1024];
    if (rf_c81_section(argv[1], &t, error, sizeof error) != 0) {
        printf("error %s\n", error);
        return 1;
    }
    printf("%d\n%d\n%d\n", t.kind, t.n_alpha, t.n_mach);
    for (int i = 0; i < t.n_alpha; i++) printf("%.17g\n", t.alpha_rad[i]);
    for (int i = 0; i < t.n_mach; i++) printf("%.17g\n", t.mach[i]);
    for (int i = 0; i < t.n_alpha * t.n_mach; i++) printf("%.17g\n", t.cl[i]);
    for (int i = 0; i < t.n_alpha * t.n_mach; i++) printf("%.17g\n", t.cd[i]);
    rf_c81_free(&t);
    return 0;
}
