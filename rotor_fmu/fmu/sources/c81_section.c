/* A C81 airfoil table read in C into the arrays the TSM kernel takes: the same steps, and the same
 * floating-point operations, as the Python engine (rotor_fmu/c81.py read_c81, then
 * rotor_fmu/airfoil.py _read_table and Section.kernel_args), so that the native FMU computes with
 * the engine's very numbers (tests/test_fmu_native.py compares them bit for bit):
 *
 * 1. the CL, CD and CM blocks in fixed 7-character columns (strict: a malformed file is an error
 *    naming the line);
 * 2. a block given for 0..180 deg only is mirrored to -180..180 (cl odd, cd even); each must span
 *    -180..180 deg;
 * 3. every block put on one grid, the union of their alphas and of their Mach numbers, by linear
 *    interpolation along alpha and then along Mach (numpy.interp's arithmetic);
 * 4. when the nodes lie on uniform grids (steps a multiple of 1e-6 deg or Mach, at most 4000
 *    points), the tables resampled onto them (kind TSM_TABLE_UNIFORM: cells found by arithmetic).
 *
 * Only the lift and drag tables are kept; the moment block's grid takes part in the union. */
#include "c81_section.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FIELD 7
#define PER_LINE 9
#define NAME_WIDTH 30
#define QUANTUM 1e-6
#define MAX_UNIFORM_POINTS 4000
static const double PI = 3.141592653589793; /* numpy.pi */

typedef struct {
    char *text;
    char **lines;
    int n, pos;
    const char *path;
    char *error;
    size_t error_size;
} reader;

typedef struct {
    int n_alpha, n_mach;
    double *alpha, *mach, *values; /* values[i * n_mach + j] */
} block;

static int fail(reader *r, int line, const char *what) {
    snprintf(r->error, r->error_size, "%.300s, line %d: %.400s", r->path, line, what);
    return -1;
}

static int next_line(reader *r, char **line) {
    if (r->pos >= r->n) return fail(r, r->n + 1, "unexpected end of the file");
    *line = r->lines[r->pos++];
    if (strchr(*line, '\t')) return fail(r, r->pos, "tab character found; C81 fields are fixed columns");
    return r->pos;
}

/* characters [a, a + w) of a line (shorter lines: what there is), blanks stripped, into buf */
static void field_text(const char *line, int a, int w, char *buf) {
    int len = (int)strlen(line), j = 0;
    for (int k = a; k < a + w && k < len; k++)
        if (!isspace((unsigned char)line[k])) buf[j++] = line[k];
    buf[j] = '\0';
}

static int blank_from(const char *line, int a) {
    for (int k = a; k < (int)strlen(line); k++)
        if (!isspace((unsigned char)line[k])) return 0;
    return 1;
}

static int parse_number(reader *r, int lineno, const char *line, int a, double *out) {
    char buf[FIELD + 1], msg[128];
    field_text(line, a, FIELD, buf);
    if (!buf[0]) {
        snprintf(msg, sizeof msg, "expected a number in columns %d-%d, found a blank field", a + 1, a + FIELD);
        return fail(r, lineno, msg);
    }
    for (char *p = buf; *p; p++)
        if (*p == 'D' || *p == 'd') *p = 'E';
    char *end;
    errno = 0;
    *out = strtod(buf, &end);
    if (*end != '\0' || !isfinite(*out)) {
        snprintf(msg, sizeof msg, "cannot read a finite number from columns %d-%d ('%s')", a + 1, a + FIELD, buf);
        return fail(r, lineno, msg);
    }
    return 0;
}

/* n fields after column 7 of the line, continued on lines of 7 blanks and up to 9 fields */
static int read_continued(reader *r, int lineno, char *line, int n, double *out) {
    int got = 0;
    for (;;) {
        int take = n - got < PER_LINE ? n - got : PER_LINE;
        for (int k = 0; k < take; k++)
            if (parse_number(r, lineno, line, FIELD * (k + 1), &out[got + k])) return -1;
        if (!blank_from(line, FIELD * (take + 1))) return fail(r, lineno, "more fields on this line than expected");
        got += take;
        if (got == n) return 0;
        if ((lineno = next_line(r, &line)) < 0) return -1;
        if (!blank_from(line, 0) && strspn(line, " ") < FIELD)
            return fail(r, lineno, "expected a continuation line starting with 7 blanks");
    }
}

static int read_block(reader *r, block *b, int n_mach, int n_alpha) {
    char *line;
    int lineno = next_line(r, &line);
    if (lineno < 0) return -1;
    char head[FIELD + 1];
    field_text(line, 0, FIELD, head);
    if (head[0]) return fail(r, lineno, "expected a Mach line (7 blanks, then the Mach numbers)");
    b->n_mach = n_mach, b->n_alpha = n_alpha;
    b->mach = malloc(sizeof(double) * (size_t)n_mach);
    b->alpha = malloc(sizeof(double) * (size_t)n_alpha);
    b->values = malloc(sizeof(double) * (size_t)n_mach * (size_t)n_alpha);
    if (!b->mach || !b->alpha || !b->values) return fail(r, lineno, "out of memory");
    if (read_continued(r, lineno, line, n_mach, b->mach)) return -1;
    for (int k = 1; k < n_mach; k++)
        if (!(b->mach[k] > b->mach[k - 1])) return fail(r, lineno, "Mach numbers must be strictly increasing");
    for (int i = 0; i < n_alpha; i++) {
        if ((lineno = next_line(r, &line)) < 0) return -1;
        field_text(line, 0, FIELD, head);
        if (!head[0]) return fail(r, lineno, "expected a row starting with an alpha in columns 1-7");
        if (parse_number(r, lineno, line, 0, &b->alpha[i])) return -1;
        if (i > 0 && !(b->alpha[i] > b->alpha[i - 1])) return fail(r, lineno, "alpha must be strictly increasing");
        if (read_continued(r, lineno, line, n_mach, &b->values[(size_t)i * (size_t)n_mach])) return -1;
    }
    return 0;
}

static void free_block(block *b) {
    free(b->alpha), free(b->mach), free(b->values);
    b->alpha = b->mach = b->values = NULL;
}

/* rotor_fmu.airfoil._full_circle: a 0..180 deg block mirrored to -180..180 (odd: cl, cm) */
static int full_circle(block *b, int odd) {
    if (!(b->alpha[0] >= 0.0)) return 0;
    int na = b->n_alpha, nm = b->n_mach, keep = 0;
    while (keep < na && -b->alpha[na - 1 - keep] < b->alpha[0]) keep++;
    int n = keep + na;
    double *alpha = malloc(sizeof(double) * (size_t)n), *values = malloc(sizeof(double) * (size_t)n * nm);
    if (!alpha || !values) return free(alpha), free(values), -1;
    for (int i = 0; i < keep; i++) {
        int src = na - 1 - i; /* neg = -alpha[::-1] */
        alpha[i] = -b->alpha[src];
        for (int j = 0; j < nm; j++) {
            double v = b->values[(size_t)src * nm + j];
            values[(size_t)i * nm + j] = odd ? -v : v;
        }
    }
    memcpy(alpha + keep, b->alpha, sizeof(double) * (size_t)na);
    memcpy(values + (size_t)keep * nm, b->values, sizeof(double) * (size_t)na * nm);
    free(b->alpha), free(b->values);
    b->alpha = alpha, b->values = values, b->n_alpha = n;
    return 0;
}

static int compare(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* numpy.unique of the concatenation of three arrays: sorted, equal values once */
static double *union_of(const double *a, int na, const double *b, int nb, const double *c, int nc, int *n) {
    double *u = malloc(sizeof(double) * (size_t)(na + nb + nc));
    if (!u) return NULL;
    memcpy(u, a, sizeof(double) * (size_t)na);
    memcpy(u + na, b, sizeof(double) * (size_t)nb);
    memcpy(u + na + nb, c, sizeof(double) * (size_t)nc);
    qsort(u, (size_t)(na + nb + nc), sizeof(double), compare);
    int k = 0;
    for (int i = 0; i < na + nb + nc; i++)
        if (i == 0 || u[i] != u[k - 1]) u[k++] = u[i];
    *n = k;
    return u;
}

/* numpy.interp(x, xp, fp) for one x, xp increasing, with numpy's arithmetic and end cases;
 * fp has stride `stride` */
static double interp(double x, const double *xp, int n, const double *fp, int stride) {
    if (n == 1) return fp[0];
    if (isnan(x)) return x;
    if (x < xp[0]) return fp[0];
    if (x > xp[n - 1]) return fp[(size_t)(n - 1) * stride];
    int lo = 0, hi = n - 1; /* the last j with xp[j] <= x */
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (xp[mid] <= x) lo = mid;
        else hi = mid;
    }
    int j = xp[hi] <= x ? hi : lo;
    double y0 = fp[(size_t)j * stride];
    if (j == n - 1 || xp[j] == x) return y0;
    double y1 = fp[(size_t)(j + 1) * stride];
    double slope = (y1 - y0) / (xp[j + 1] - xp[j]);
    double y = slope * (x - xp[j]) + y0;
    if (isnan(y)) {
        y = slope * (x - xp[j + 1]) + y1;
        if (isnan(y) && y0 == y1) y = y0;
    }
    return y;
}

/* rotor_fmu.airfoil._block_on: a block's values on the grid alpha[na] x mach[nm] */
static double *block_on(const double *b_alpha, int b_na, const double *b_mach, int b_nm, const double *values,
                        const double *alpha, int na, const double *mach, int nm) {
    double *cols = malloc(sizeof(double) * (size_t)na * b_nm), *out = malloc(sizeof(double) * (size_t)na * nm);
    if (!cols || !out) return free(cols), free(out), NULL;
    for (int j = 0; j < b_nm; j++)
        for (int i = 0; i < na; i++) cols[(size_t)i * b_nm + j] = interp(alpha[i], b_alpha, b_na, values + j, b_nm);
    for (int i = 0; i < na; i++)
        for (int k = 0; k < nm; k++) out[(size_t)i * nm + k] = interp(mach[k], b_mach, b_nm, cols + (size_t)i * b_nm, 1);
    free(cols);
    return out;
}

static long long gcd(long long a, long long b) {
    if (a < 0) a = -a;
    if (b < 0) b = -b;
    while (b) {
        long long t = a % b;
        a = b, b = t;
    }
    return a;
}

/* rotor_fmu.airfoil.uniform_grid: the coarsest uniform grid holding every node, or NULL */
static double *uniform_grid(const double *nodes, int n, int *n_out) {
    long long *steps = malloc(sizeof(long long) * (size_t)n);
    if (!steps) return NULL;
    long long step = 0;
    for (int i = 0; i < n; i++) {
        double d = nodes[i] - nodes[0];
        double s = nearbyint(d / QUANTUM);
        if (fabs(s * QUANTUM - d) > 0.01 * QUANTUM) return free(steps), NULL;
        steps[i] = (long long)s;
        step = gcd(step, steps[i]);
    }
    if (step == 0) return free(steps), NULL;
    long long count = steps[n - 1] / step + 1;
    if (count > MAX_UNIFORM_POINTS) return free(steps), NULL;
    double *grid = malloc(sizeof(double) * (size_t)count);
    if (!grid) return free(steps), NULL;
    double h = (double)step * QUANTUM;
    for (long long k = 0; k < count; k++) grid[k] = nodes[0] + (double)k * h;
    grid[count - 1] = nodes[n - 1];
    for (int i = 0; i < n; i++) grid[steps[i] / step] = nodes[i];
    free(steps);
    *n_out = (int)count;
    return grid;
}

static char *read_text(const char *path, char *error, size_t error_size) {
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(error, error_size, "%.600s: cannot be read (%s)", path, strerror(errno));
        return NULL;
    }
    size_t cap = 1 << 16, n = 0;
    char *text = malloc(cap + 1);
    size_t got;
    while (text && (got = fread(text + n, 1, cap - n, f)) > 0) {
        n += got;
        if (n == cap) {
            char *more = realloc(text, 2 * cap + 1);
            if (!more) free(text);
            text = more, cap *= 2;
        }
    }
    fclose(f);
    if (!text) snprintf(error, error_size, "%.600s: out of memory", path);
    else text[n] = '\0';
    return text;
}

int rf_c81_section(const char *path, rf_c81 *out, char *error, size_t error_size) {
    memset(out, 0, sizeof *out);
    reader r = {0};
    r.path = path, r.error = error, r.error_size = error_size;
    if (!(r.text = read_text(path, error, error_size))) return -1;
    int cap = 1;
    for (char *p = r.text; *p; p++) cap += *p == '\n';
    r.lines = malloc(sizeof(char *) * (size_t)cap);
    block b[3] = {{0}};
    double *alpha = NULL, *mach = NULL, *cl = NULL, *cd = NULL;
    int status = -1, na = 0, nm = 0;
    if (!r.lines) {
        fail(&r, 0, "out of memory");
        goto done;
    }
    for (char *p = r.text; *p || r.n == 0;) { /* lines without their "\n" or "\r\n" */
        char *e = strchr(p, '\n');
        r.lines[r.n++] = p;
        if (!e) break;
        *e = '\0';
        if (e > p && e[-1] == '\r') e[-1] = '\0';
        p = e + 1;
        if (!*p) break;
    }
    char *line;
    int lineno = next_line(&r, &line);
    if (lineno < 0) goto done;
    int len = (int)strlen(line);
    while (len > 0 && isspace((unsigned char)line[len - 1])) len--;
    if (len < NAME_WIDTH + 12 || !blank_from(line, NAME_WIDTH + 12)) {
        fail(&r, lineno, "expected a 30-character name and six 2-digit counts in columns 31-42");
        goto done;
    }
    int counts[6];
    for (int k = 0; k < 6; k++) {
        char f[3] = {line[NAME_WIDTH + 2 * k], line[NAME_WIDTH + 2 * k + 1], 0};
        char *s = f[0] == ' ' ? f + 1 : f;
        if (!isdigit((unsigned char)s[0]) || (s[1] && !isdigit((unsigned char)s[1])) || atoi(s) < 1) {
            fail(&r, lineno, "the counts in columns 31-42 must be 2-digit numbers from 1 to 99");
            goto done;
        }
        counts[k] = atoi(s);
    }
    for (int k = 0; k < 3; k++)
        if (read_block(&r, &b[k], counts[2 * k], counts[2 * k + 1])) goto done;
    while (r.pos < r.n) {
        if ((lineno = next_line(&r, &line)) < 0) goto done;
        if (!blank_from(line, 0)) {
            fail(&r, lineno, "unexpected text after the CM block (check the counts in line 1)");
            goto done;
        }
    }
    static const char *const names[3] = {"CL", "CD", "CM"};
    for (int k = 0; k < 3; k++) {
        if (full_circle(&b[k], k != 1)) {
            fail(&r, 0, "out of memory");
            goto done;
        }
        if (b[k].alpha[0] > -180.0 + 1e-9 || b[k].alpha[b[k].n_alpha - 1] < 180.0 - 1e-9) {
            snprintf(error, error_size,
                     "%.300s: the %s block spans alpha %g..%g deg; the TSM needs -180..180 deg (or 0..180 for a "
                     "symmetric section)",
                     path, names[k], b[k].alpha[0], b[k].alpha[b[k].n_alpha - 1]);
            goto done;
        }
    }
    double *alpha_deg = union_of(b[0].alpha, b[0].n_alpha, b[1].alpha, b[1].n_alpha, b[2].alpha, b[2].n_alpha, &na);
    mach = union_of(b[0].mach, b[0].n_mach, b[1].mach, b[1].n_mach, b[2].mach, b[2].n_mach, &nm);
    if (!alpha_deg || !mach) {
        free(alpha_deg);
        fail(&r, 0, "out of memory");
        goto done;
    }
    /* Section.alpha_rad = numpy.deg2rad(alpha); the blocks on the common grid (in degrees) */
    alpha = malloc(sizeof(double) * (size_t)na);
    cl = block_on(b[0].alpha, b[0].n_alpha, b[0].mach, b[0].n_mach, b[0].values, alpha_deg, na, mach, nm);
    cd = block_on(b[1].alpha, b[1].n_alpha, b[1].mach, b[1].n_mach, b[1].values, alpha_deg, na, mach, nm);
    if (!alpha || !cl || !cd) {
        free(alpha_deg);
        fail(&r, 0, "out of memory");
        goto done;
    }
    for (int i = 0; i < na; i++) alpha[i] = alpha_deg[i] * (PI / 180.0);
    free(alpha_deg);
    /* Section.kernel_args: uniform grids when the nodes allow, the tables resampled onto them */
    double *nodes_deg = malloc(sizeof(double) * (size_t)na);
    int nua = 0, num = 0;
    double *ua = NULL, *um = NULL;
    if (nodes_deg) {
        for (int i = 0; i < na; i++) nodes_deg[i] = alpha[i] * (180.0 / PI); /* numpy.rad2deg */
        ua = uniform_grid(nodes_deg, na, &nua);
        um = uniform_grid(mach, nm, &num);
        free(nodes_deg);
    }
    out->kind = TSM_TABLE;
    if (ua && um) {
        for (int i = 0; i < nua; i++) ua[i] = ua[i] * (PI / 180.0);
        double *ucl = block_on(alpha, na, mach, nm, cl, ua, nua, um, num);
        double *ucd = block_on(alpha, na, mach, nm, cd, ua, nua, um, num);
        if (ucl && ucd) {
            free(alpha), free(mach), free(cl), free(cd);
            alpha = ua, mach = um, cl = ucl, cd = ucd, na = nua, nm = num;
            ua = um = NULL;
            out->kind = TSM_TABLE_UNIFORM;
        } else {
            free(ucl), free(ucd);
        }
    }
    free(ua), free(um);
    out->n_alpha = na, out->n_mach = nm;
    out->alpha_rad = alpha, out->mach = mach, out->cl = cl, out->cd = cd;
    alpha = mach = cl = cd = NULL;
    status = 0;
done:
    for (int k = 0; k < 3; k++) free_block(&b[k]);
    free(alpha), free(mach), free(cl), free(cd);
    free(r.lines), free(r.text);
    return status;
}

void rf_c81_free(rf_c81 *t) {
    free(t->alpha_rad), free(t->mach), free(t->cl), free(t->cd);
    memset(t, 0, sizeof *t);
}
