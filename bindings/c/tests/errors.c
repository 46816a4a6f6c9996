/* The error paths of the C ABI: a missing file, a malformed file, a
 * band-pass violation and a null handle each give their status code and a
 * message naming the problem, and change nothing.
 *
 *   errors GOOD.stl SCRATCH_DIR
 */
#include <stdio.h>
#include <string.h>

#include "surface.h"

static int failures = 0;

/* Checks that `got` is `want` and that the last error (of `handle`, or of
 * the thread for NULL) contains `needle`. */
static void expect(const char *what, SurfaceStatus got, SurfaceStatus want, const SurfaceHandle *handle,
                   const char *needle) {
    char message[1024];
    size_t length = 0;
    surface_last_error(handle, message, sizeof message, &length);
    int ok = got == want && length > 0 && strstr(message, needle) != NULL;
    printf("%s %s: %s: %s\n", ok ? "ok  " : "FAIL", what, surface_status_name(got), message);
    if (!ok) {
        failures++;
    }
}

int main(int argc, char **argv) {
    if (argc != 3) {
        fprintf(stderr, "usage: %s GOOD.stl SCRATCH_DIR\n", argv[0]);
        return 2;
    }
    char path[4096];

    SurfaceHandle *s = (SurfaceHandle *)1;
    snprintf(path, sizeof path, "%s/no-such-file.stl", argv[2]);
    expect("missing file", surface_new_from_file(path, SURFACE_FORMAT_GUESS, &s), SURFACE_ERROR_READ, NULL,
           "no-such-file.stl");
    if (s != NULL) {
        printf("FAIL missing file: the handle slot was not set to NULL\n");
        failures++;
    }

    snprintf(path, sizeof path, "%s/malformed.stl", argv[2]);
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        perror(path);
        return 2;
    }
    fputs("solid broken\n  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n      vertex 1 0 zero\n", f);
    fclose(f);
    expect("malformed file", surface_new_from_file(path, SURFACE_FORMAT_GUESS, &s), SURFACE_ERROR_READ, NULL,
           "line 5");

    if (surface_new_from_file(argv[1], SURFACE_FORMAT_GUESS, &s) != SURFACE_OK) {
        fprintf(stderr, "cannot load %s\n", argv[1]);
        return 2;
    }
    double before, after;
    surface_volume(s, &before);
    SurfaceSmoothParams params;
    surface_smooth_params_default(SURFACE_SMOOTH_TAUBIN, &params);
    params.lambda = 0.5;
    params.mu = -0.4;
    expect("band-pass violation", surface_smooth(s, &params, NULL), SURFACE_ERROR_BAD_PARAMETERS, s,
           "must be less than -lambda");
    surface_volume(s, &after);
    if (before != after) {
        printf("FAIL band-pass violation: the surface changed\n");
        failures++;
    }
    expect("failed load keeps the surface", surface_load(s, path, SURFACE_FORMAT_ASCII), SURFACE_ERROR_READ, s,
           "line 5");
    surface_volume(s, &after);
    if (before != after) {
        printf("FAIL failed load: the surface changed\n");
        failures++;
    }

    double volume;
    expect("null handle", surface_volume(NULL, &volume), SURFACE_ERROR_NULL_POINTER, NULL, "null pointer");
    expect("null output", surface_volume(s, NULL), SURFACE_ERROR_NULL_POINTER, s, "null pointer");
    surface_free(NULL);
    surface_free(s);

    printf("%d failure(s)\n", failures);
    return failures == 0 ? 0 : 1;
}
