/* A C81 airfoil table in C: the arrays the TSM kernel takes (tsm_section), exactly as the Python
 * engine makes them (see c81_section.c). */
#ifndef C81_SECTION_H
#define C81_SECTION_H

#include <stddef.h>

#include "tsm_kernel.h"

typedef struct {
    int kind; /* TSM_TABLE or TSM_TABLE_UNIFORM */
    int n_alpha, n_mach;
    double *alpha_rad, *mach, *cl, *cd; /* malloc'd; cl, cd row-major n_alpha x n_mach */
} rf_c81;

/* 0, or -1 with the message (naming the file and line) in error. */
int rf_c81_section(const char *path, rf_c81 *out, char *error, size_t error_size);
void rf_c81_free(rf_c81 *table);

#endif
