/* Loads an STL file, prints its measures, denoises it with five Taubin pairs
 * (the defaults), prints them again with the report, and asks a few signed
 * distances, one point at a time and as an array.
 *
 *   bunny FILE.stl
 */
#include <stdio.h>
#include <stdlib.h>

#include "surface.h"

/* Prints the failed call, its status and the message, and exits. */
static void check(SurfaceStatus status, const SurfaceHandle *handle, const char *call) {
    if (status == SURFACE_OK) {
        return;
    }
    char message[1024];
    surface_last_error(handle, message, sizeof message, NULL);
    fprintf(stderr, "%s: %s: %s\n", call, surface_status_name(status), message);
    exit(1);
}

static void print_measures(const SurfaceHandle *s, const char *when) {
    double volume, area;
    check(surface_volume(s, &volume), s, "surface_volume");
    check(surface_area(s, &area), s, "surface_area");
    printf("%s volume %.15e\n", when, volume);
    printf("%s area %.15e\n", when, area);
}

int main(int argc, char **argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: %s FILE.stl\n", argv[0]);
        return 2;
    }
    SurfaceHandle *s = NULL;
    check(surface_new_from_file(argv[1], SURFACE_FORMAT_GUESS, &s), NULL, "surface_new_from_file");

    size_t facets, vertices;
    bool closed, oriented;
    check(surface_facet_count(s, &facets), s, "surface_facet_count");
    check(surface_vertex_count(s, &vertices), s, "surface_vertex_count");
    check(surface_is_closed(s, &closed), s, "surface_is_closed");
    check(surface_is_oriented(s, &oriented), s, "surface_is_oriented");
    printf("facets %zu\nvertices %zu\nclosed %d\noriented %d\n", facets, vertices, closed, oriented);
    print_measures(s, "before");

    SurfaceSmoothParams params;
    SurfaceSmoothReport report;
    check(surface_smooth_params_default(SURFACE_SMOOTH_TAUBIN, &params), NULL, "surface_smooth_params_default");
    check(surface_smooth(s, &params, &report), s, "surface_smooth");
    printf("laplacian applications %llu\nsmooth status %d\n",
           (unsigned long long)report.laplacian_applications, report.status);
    print_measures(s, "after");

    /* The centroid is inside, a point far above the box is outside. */
    double centroid[3], min[3], max[3];
    check(surface_centroid(s, centroid), s, "surface_centroid");
    check(surface_bounding_box(s, min, max), s, "surface_bounding_box");
    double points[2][3] = {
        {centroid[0], centroid[1], centroid[2]},
        {centroid[0], centroid[1], max[2] + (max[2] - min[2])},
    };
    double one[2], many[2];
    for (int i = 0; i < 2; i++) {
        check(surface_signed_distance(s, points[i], &one[i]), s, "surface_signed_distance");
    }
    check(surface_signed_distances(s, &points[0][0], 2, many), s, "surface_signed_distances");
    for (int i = 0; i < 2; i++) {
        printf("signed distance %d %.15e\n", i, one[i]);
        if (one[i] != many[i]) {
            fprintf(stderr, "point %d: one-point %.17g, array %.17g\n", i, one[i], many[i]);
            return 1;
        }
    }
    if (!(one[0] < 0.0 && one[1] > 0.0)) {
        fprintf(stderr, "the centroid should be inside and the far point outside\n");
        return 1;
    }
    surface_free(s);
    return 0;
}
