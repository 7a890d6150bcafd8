/* A bounding-volume hierarchy over the scene's bounded objects (spheres and
 * boxes; planes are unbounded and always tested), so that a ray tests the
 * few objects near its path instead of all of them, and the scene's
 * nearest-hit queries that use it (or, without it, test every object).
 * Built once by the scene loader; read-only afterwards. */
#include "scene_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define LEAF_MAX 1
#define BINS 12
#define STACK 96

typedef struct node {
    double lo[3], hi[3];
    uint32_t first;           /* leaf: first index; inner: right child */
    uint16_t count;           /* objects in a leaf; 0 for an inner node */
    uint16_t axis;            /* inner: split axis (left child follows the node) */
} node;

typedef struct dof__accel {
    node *nodes;
    size_t n_nodes;
    uint32_t *index;          /* object indices, leaves point into it */
    uint32_t *unbounded;      /* planes */
    size_t n_unbounded;
} accel;

typedef struct item {
    double lo[3], hi[3], c[3];
    uint32_t obj;
} item;

static void xf_corner(const dof_object *o, double x, double y, double z, double out[3])
{
    int i;
    for (i = 0; i < 3; i++)
        out[i] = o->to_world.m[i][0] * x + o->to_world.m[i][1] * y +
                 o->to_world.m[i][2] * z + o->to_world.m[i][3];
}

/* World-space bounds of a sphere or box: the object-space box's eight
 * corners mapped to world space, widened by a few ulps of their magnitude
 * so that rounding can never make the hierarchy miss a hit the object test
 * would find. */
static void object_bounds(const dof_object *o, double lo[3], double hi[3])
{
    double a[3], b[3];
    int i, k;
    if (o->kind == DOF_SPHERE) {
        a[0] = o->p.x - o->r; a[1] = o->p.y - o->r; a[2] = o->p.z - o->r;
        b[0] = o->p.x + o->r; b[1] = o->p.y + o->r; b[2] = o->p.z + o->r;
    } else {
        a[0] = o->p.x; a[1] = o->p.y; a[2] = o->p.z;
        b[0] = o->q.x; b[1] = o->q.y; b[2] = o->q.z;
    }
    if (!o->transformed) {
        memcpy(lo, a, sizeof a);
        memcpy(hi, b, sizeof b);
    } else {
        for (i = 0; i < 3; i++) {
            lo[i] = INFINITY;
            hi[i] = -INFINITY;
        }
        for (k = 0; k < 8; k++) {
            double c[3];
            xf_corner(o, k & 1 ? b[0] : a[0], k & 2 ? b[1] : a[1], k & 4 ? b[2] : a[2], c);
            for (i = 0; i < 3; i++) {
                lo[i] = c[i] < lo[i] ? c[i] : lo[i];
                hi[i] = c[i] > hi[i] ? c[i] : hi[i];
            }
        }
    }
    for (i = 0; i < 3; i++) {
        double m = fabs(lo[i]) > fabs(hi[i]) ? fabs(lo[i]) : fabs(hi[i]);
        /* 1e-12 (m + extent) without forming an extent that could overflow */
        double pad = 1e-12 * m + (1e-12 * hi[i] - 1e-12 * lo[i]) + 1e-300;
        lo[i] -= pad;
        hi[i] += pad;
    }
}

/* Bounds a hierarchy can hold: finite, so that centroids and bins are. */
static int finite_bounds(const double lo[3], const double hi[3])
{
    int i;
    for (i = 0; i < 3; i++)
        if (!(lo[i] > -INFINITY && hi[i] < INFINITY))
            return 0;
    return 1;
}

static double area(const double lo[3], const double hi[3])
{
    double x = hi[0] - lo[0], y = hi[1] - lo[1], z = hi[2] - lo[2];
    return x * y + y * z + z * x;
}

static void grow(double lo[3], double hi[3], const double a[3], const double b[3])
{
    int i;
    for (i = 0; i < 3; i++) {
        lo[i] = a[i] < lo[i] ? a[i] : lo[i];
        hi[i] = b[i] > hi[i] ? b[i] : hi[i];
    }
}

static void empty(double lo[3], double hi[3])
{
    int i;
    for (i = 0; i < 3; i++) {
        lo[i] = INFINITY;
        hi[i] = -INFINITY;
    }
}

typedef struct builder {
    item *items;
    node *nodes;
    size_t n_nodes, cap;
} builder;

/* The bin of a centroid coordinate c, clamped before the conversion to
 * int: where the centroids' spread overflows (scale 0, c - lo infinite) or
 * is nearly subnormal (scale infinite), the product can be NaN or
 * infinite; NaN goes to bin 0. */
static int bin_of(double c, double lo, double scale)
{
    double t = (c - lo) * scale;
    return t > 0 ? (t < BINS ? (int)t : BINS - 1) : 0;
}

/* Splits items[begin, end) by a binned surface-area heuristic on the axis of
 * largest centroid spread; falls back to the median when all centroids
 * coincide.  Returns the split point and the axis. */
static size_t split(item *it, size_t begin, size_t end, int *axis_out)
{
    double clo[3], chi[3], best = INFINITY;
    int axis = 0, i, b, best_b = -1;
    size_t k, n = end - begin, mid;
    empty(clo, chi);
    for (k = begin; k < end; k++)
        grow(clo, chi, it[k].c, it[k].c);
    for (i = 1; i < 3; i++)
        if (chi[i] - clo[i] > chi[axis] - clo[axis])
            axis = i;
    *axis_out = axis;
    if (!(chi[axis] > clo[axis])) {
        mid = begin + n / 2;
        return mid;
    }
    {
        double blo[BINS][3], bhi[BINS][3], scale = BINS / (chi[axis] - clo[axis]);
        size_t cnt[BINS];
        for (b = 0; b < BINS; b++) {
            empty(blo[b], bhi[b]);
            cnt[b] = 0;
        }
        for (k = begin; k < end; k++) {
            int bi = bin_of(it[k].c[axis], clo[axis], scale);
            cnt[bi]++;
            grow(blo[bi], bhi[bi], it[k].lo, it[k].hi);
        }
        for (b = 0; b < BINS - 1; b++) {
            double llo[3], lhi[3], rlo[3], rhi[3], cost;
            size_t nl = 0, nr = 0;
            int j;
            empty(llo, lhi);
            empty(rlo, rhi);
            for (j = 0; j <= b; j++) {
                if (cnt[j])
                    grow(llo, lhi, blo[j], bhi[j]);
                nl += cnt[j];
            }
            for (j = b + 1; j < BINS; j++) {
                if (cnt[j])
                    grow(rlo, rhi, blo[j], bhi[j]);
                nr += cnt[j];
            }
            if (!nl || !nr)
                continue;
            cost = (double)nl * area(llo, lhi) + (double)nr * area(rlo, rhi);
            if (cost < best) {
                best = cost;
                best_b = b;
            }
        }
        if (best_b < 0)
            return begin + n / 2;
        /* partition by bin */
        {
            size_t l = begin, r = end;
            while (l < r) {
                int bi = bin_of(it[l].c[axis], clo[axis], scale);
                if (bi <= best_b) {
                    l++;
                } else {
                    item t = it[l];
                    it[l] = it[--r];
                    it[r] = t;
                }
            }
            mid = l;
        }
        if (mid == begin || mid == end)
            mid = begin + n / 2;
        return mid;
    }
}

/* Moves the k-th smallest centroid (on `axis`) of it[begin, end) to
 * position k, smaller ones before it (Hoare's selection; no global state,
 * so scenes may be built on several threads at once). */
static void select_kth(item *it, size_t begin, size_t end, size_t k, int axis)
{
    while (end - begin > 1) {
        double pivot = it[begin + (end - begin) / 2].c[axis];
        size_t l = begin, r = end - 1;
        while (l <= r) {
            while (it[l].c[axis] < pivot)
                l++;
            while (it[r].c[axis] > pivot)
                r--;
            if (l <= r) {
                item t = it[l];
                it[l] = it[r];
                it[r] = t;
                l++;
                if (r == 0)
                    break;
                r--;
            }
        }
        if (k <= r)
            end = r + 1;
        else if (k >= l)
            begin = l;
        else
            return;
    }
}

/* Builds the subtree over items[begin, end) at nodes[at]; recursion depth is
 * bounded because a degenerate split falls back to the median (depth at
 * most log2 of the object count plus the SAH levels, far below STACK). */
static void build(builder *B, size_t at, size_t begin, size_t end, int depth)
{
    node *nd = &B->nodes[at];
    size_t k, mid;
    int axis;
    empty(nd->lo, nd->hi);
    for (k = begin; k < end; k++)
        grow(nd->lo, nd->hi, B->items[k].lo, B->items[k].hi);
    if (end - begin <= LEAF_MAX || depth >= STACK / 2 - 2) {
        nd->first = (uint32_t)begin;
        nd->count = (uint16_t)(end - begin);
        nd->axis = 0;
        if (end - begin > 0xffff)
            nd->count = 0xffff;   /* unreachable: depth cap far above log2(1e6) */
        return;
    }
    mid = split(B->items, begin, end, &axis);
    if (depth > 40) {
        /* pathological SAH chains: a median split guarantees balance */
        mid = begin + (end - begin) / 2;
        select_kth(B->items, begin, end, mid, axis);
    }
    {
        size_t left = B->n_nodes++, right;
        build(B, left, begin, mid, depth + 1);
        right = B->n_nodes++;
        build(B, right, mid, end, depth + 1);
        nd = &B->nodes[at];
        nd->first = (uint32_t)right;
        nd->count = 0;
        nd->axis = (uint16_t)axis;
        (void)left;
    }
}

dof_status dof__accel_build(dof_scene *sc)
{
    accel *A;
    builder B;
    size_t i, nb = 0, nu = 0;
    if (!sc || sc->accel)
        return DOF_OK;
    A = calloc(1, sizeof *A);
    if (!A)
        return DOF_ERR_NO_MEMORY;
    /* planes, and objects whose bounds reach past the doubles, are tested
     * by every ray */
    for (i = 0; i < sc->n_objects; i++) {
        double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
        if (sc->objects[i].kind == DOF_PLANE)
            nu++;
        else {
            object_bounds(&sc->objects[i], lo, hi);
            nu += !finite_bounds(lo, hi);
        }
    }
    nb = sc->n_objects - nu;
    B.items = nb ? malloc(nb * sizeof *B.items) : NULL;
    B.cap = nb ? 2 * nb : 1;
    B.nodes = malloc(B.cap * sizeof *B.nodes);
    A->index = nb ? malloc(nb * sizeof *A->index) : NULL;
    A->unbounded = nu ? malloc(nu * sizeof *A->unbounded) : NULL;
    if ((nb && (!B.items || !A->index)) || !B.nodes || (nu && !A->unbounded)) {
        free(B.items);
        free(B.nodes);
        free(A->index);
        free(A->unbounded);
        free(A);
        return DOF_ERR_NO_MEMORY;
    }
    nb = 0;
    for (i = 0; i < sc->n_objects; i++) {
        const dof_object *o = &sc->objects[i];
        double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
        if (o->kind != DOF_PLANE)
            object_bounds(o, lo, hi);
        if (o->kind == DOF_PLANE || !finite_bounds(lo, hi)) {
            A->unbounded[A->n_unbounded++] = (uint32_t)i;
            continue;
        }
        memcpy(B.items[nb].lo, lo, sizeof lo);
        memcpy(B.items[nb].hi, hi, sizeof hi);
        /* halves first: lo + hi can overflow where both are near 1e308 */
        B.items[nb].c[0] = 0.5 * lo[0] + 0.5 * hi[0];
        B.items[nb].c[1] = 0.5 * lo[1] + 0.5 * hi[1];
        B.items[nb].c[2] = 0.5 * lo[2] + 0.5 * hi[2];
        B.items[nb].obj = (uint32_t)i;
        nb++;
    }
    B.n_nodes = 1;
    if (nb)
        build(&B, 0, 0, nb, 0);
    else {
        empty(B.nodes[0].lo, B.nodes[0].hi);
        B.nodes[0].first = 0;
        B.nodes[0].count = 0;
        B.nodes[0].axis = 0;
    }
    for (i = 0; i < nb; i++)
        A->index[i] = B.items[i].obj;
    free(B.items);
    A->nodes = B.nodes;
    A->n_nodes = nb ? B.n_nodes : 0;
    sc->accel = A;
    return DOF_OK;
}

void dof__accel_free(dof_scene *sc)
{
    accel *A;
    if (!sc || !sc->accel)
        return;
    A = sc->accel;
    free(A->nodes);
    free(A->index);
    free(A->unbounded);
    free(A);
    sc->accel = NULL;
}

/* Whether the ray's parameter interval [tn, tf] meets the node's box.  NaN
 * (an origin on a slab plane with a zero direction component: 0 x inf)
 * leaves that slab unconstrained, which can only add work, never miss. */
static int slab(const node *nd, const double o[3], const double inv[3], double tn,
                double tf)
{
    int i;
    for (i = 0; i < 3; i++) {
        double t0 = (nd->lo[i] - o[i]) * inv[i], t1 = (nd->hi[i] - o[i]) * inv[i];
        if (t0 > t1) {
            double t = t0;
            t0 = t1;
            t1 = t;
        }
        if (t0 > tn)
            tn = t0;
        if (t1 < tf)
            tf = t1;
        if (tn > tf)
            return 0;
    }
    return 1;
}

static int accel_nearest(const dof_scene *sc, const dof_ray *ray, double tmin,
                         double tmax, size_t *obj, int *face, double *t_out)
{
    const accel *A = sc->accel;
    double o[3], inv[3], best = tmax;
    uint32_t stack[STACK];
    int sp = 0, found = 0, f = 0, i;
    size_t k;
    o[0] = ray->origin.x; o[1] = ray->origin.y; o[2] = ray->origin.z;
    inv[0] = 1.0 / ray->dir.x; inv[1] = 1.0 / ray->dir.y; inv[2] = 1.0 / ray->dir.z;
    for (k = 0; k < A->n_unbounded; k++) {
        double t = dof__hit_object(&sc->objects[A->unbounded[k]], ray, tmin, &f);
        if (t < best) {
            best = t;
            *obj = A->unbounded[k];
            *face = f;
            found = 1;
        }
    }
    if (A->n_nodes)
        stack[sp++] = 0;
    while (sp > 0) {
        const node *nd = &A->nodes[stack[--sp]];
        /* the interval is widened by a few ulps (Ize, "Robust BVH Ray
         * Traversal", 2013) on top of the padded boxes */
        if (!slab(nd, o, inv, tmin, best * (1.0 + 1e-15)))
            continue;
        if (nd->count) {
            for (i = 0; i < nd->count; i++) {
                uint32_t ob = A->index[nd->first + (uint32_t)i];
                double t = dof__hit_object(&sc->objects[ob], ray, tmin, &f);
                if (t < best) {
                    best = t;
                    *obj = ob;
                    *face = f;
                    found = 1;
                }
            }
        } else {
            uint32_t left = (uint32_t)(nd - A->nodes) + 1, right = nd->first;
            /* near child last, so it is popped first */
            if (inv[nd->axis] < 0) {
                stack[sp++] = left;
                stack[sp++] = right;
            } else {
                stack[sp++] = right;
                stack[sp++] = left;
            }
        }
    }
    if (found)
        *t_out = best;
    return found;
}

int dof__scene_nearest(const dof_scene *sc, const dof_ray *ray, double tmin, double tmax,
                       size_t *obj, int *face, double *t_out)
{
    double best = tmax;
    size_t i, bi = 0;
    int found = 0, f = 0, bf = 0;
    if (sc->accel)
        return accel_nearest(sc, ray, tmin, tmax, obj, face, t_out);
    for (i = 0; i < sc->n_objects; i++) {
        double t = dof__hit_object(&sc->objects[i], ray, tmin, &f);
        if (t < best) {
            best = t;
            bi = i;
            bf = f;
            found = 1;
        }
    }
    if (found) {
        *obj = bi;
        *face = bf;
        *t_out = best;
    }
    return found;
}

int dof_scene_intersect(const dof_scene *scene, const dof_ray *ray,
                        double tmin, dof_hit_info *hit)
{
    size_t obj = 0;
    int face = 0;
    double t = INFINITY;
    if (!scene || !ray)
        return 0;
    if (!dof__scene_nearest(scene, ray, tmin, INFINITY, &obj, &face, &t))
        return 0;
    if (hit) {
        hit->t = t;
        hit->object = obj;
        hit->face = face;
    }
    return 1;
}

int dof__nearest_among(const dof_scene *scene, const dof_ray *ray, const uint32_t *cand,
                       int n, dof_hit_info *hit)
{
    size_t obj = 0;
    int face = 0, f = 0, k, found = 0;
    double best = INFINITY;
    if (n < 0)
        return dof_scene_intersect(scene, ray, 0.0, hit);
    for (k = 0; k < n; k++) {
        double t = dof__hit_object(&scene->objects[cand[k]], ray, 0.0, &f);
        if (t < best || (t == best && found && cand[k] < obj)) {
            best = t;
            obj = cand[k];
            face = f;
            found = 1;
        }
    }
    if (found) {
        hit->t = best;
        hit->object = obj;
        hit->face = face;
    }
    return found;
}

/* Camera-ray culling.  Where in the image a lens ray can meet a
 * world-space box: a lens ray through image position p, from lens point o,
 * crosses axial depth z at a point whose pinhole image is p moved by
 * (1/z - 1/F) o in units of the image plane at unit depth (the blur of
 * depth z, as in dof_coc_px); so the image positions whose rays can meet
 * the box are its projection grown by that blur at the worst depth of the
 * box (and a pixel for rounding).  Writes [q0, q1] x [q2, q3] in pixels
 * and the box's farthest axial depth; 0 for a box reaching to or behind
 * the lens plane, which has no projection (every position may see it). */
static int footprint(const dof_camera *cam, const double lo[3], const double hi[3],
                     double lens_reach, double q[4], double *zfar, double *blur_px)
{
    double u0 = INFINITY, u1 = -INFINITY, v0 = INFINITY, v1 = -INFINITY;
    double zmin = INFINITY, zmax = -INFINITY, blur, px_per_unit, grow;
    int k;
    for (k = 0; k < 8; k++) {
        double p[3], x, y, z;
        p[0] = (k & 1 ? hi[0] : lo[0]) - cam->eye.x;
        p[1] = (k & 2 ? hi[1] : lo[1]) - cam->eye.y;
        p[2] = (k & 4 ? hi[2] : lo[2]) - cam->eye.z;
        x = p[0] * cam->right.x + p[1] * cam->right.y + p[2] * cam->right.z;
        y = p[0] * cam->up.x + p[1] * cam->up.y + p[2] * cam->up.z;
        z = p[0] * cam->forward.x + p[1] * cam->forward.y + p[2] * cam->forward.z;
        if (!(z > 1e-9 * (fabs(x) + fabs(y) + fabs(z))) || !isfinite(x + y))
            return 0;
        zmin = z < zmin ? z : zmin;
        zmax = z > zmax ? z : zmax;
        x /= z;
        y /= z;
        u0 = x < u0 ? x : u0;
        u1 = x > u1 ? x : u1;
        v0 = y < v0 ? y : v0;
        v1 = y > v1 ? y : v1;
    }
    /* the worst |1/z - 1/F| over [zmin, zmax] is at an end */
    blur = fabs(1.0 / zmin - cam->inv_focus);
    if (fabs(1.0 / zmax - cam->inv_focus) > blur)
        blur = fabs(1.0 / zmax - cam->inv_focus);
    px_per_unit = cam->width / (2.0 * cam->tan_half_w);
    /* one pixel of margin for rounding, plus the blur */
    grow = blur * lens_reach * px_per_unit + 1.0;
    q[0] = (u0 / cam->tan_half_w + 1.0) * 0.5 * cam->width - grow;
    q[1] = (u1 / cam->tan_half_w + 1.0) * 0.5 * cam->width + grow;
    q[2] = (1.0 - v1 / cam->tan_half_h) * 0.5 * cam->height - grow;
    q[3] = (1.0 - v0 / cam->tan_half_h) * 0.5 * cam->height + grow;
    *zfar = zmax;
    *blur_px = grow - 1.0;
    return 1;
}

/* Whether a world-space box can meet a lens ray of an image position in
 * [x0, x1] x [y0, y1]. */
static int reaches(const dof_camera *cam, const double lo[3], const double hi[3],
                   double x0, double y0, double x1, double y1, double lens_reach)
{
    double q[4], zfar, blur;
    if (!footprint(cam, lo, hi, lens_reach, q, &zfar, &blur))
        return 1;
    return q[0] <= x1 && q[1] >= x0 && q[2] <= y1 && q[3] >= y0;
}

/* How far from the centre a lens point reaches, m: the radius for a disk or
 * polygon (tips on the circle), the half-diagonal for a square. */
static double lens_reach_of(const dof_camera *cam)
{
    return cam->lens_radius * (cam->lens.aperture == DOF_APERTURE_SQUARE ? 1.4142135623730951 : 1.0) *
           (1.0 + 1e-9);
}

int dof__object_footprint(const dof_scene *sc, const dof_camera *cam, size_t obj, double q[4],
                          double *width_px, double *blur_px)
{
    const dof_object *o = &sc->objects[obj];
    double lo[3], hi[3], zfar;
    if (o->kind == DOF_PLANE)
        return 0;
    object_bounds(o, lo, hi);
    if (!finite_bounds(lo, hi) || !footprint(cam, lo, hi, lens_reach_of(cam), q, &zfar, blur_px))
        return 0;
    /* Its smallest width on the image: the minimum width of the convex
     * hull of its object-space box's projected corners (a sphere's: its
     * diameter at its farthest depth).  A convex polygon is narrowest
     * across one of its edges, and no direction is narrower than that, so
     * the least spread across the direction of any two corners is it. */
    if (o->kind == DOF_SPHERE) {
        double s = INFINITY;
        int i;
        for (i = 0; i < 3; i++) {
            double c = o->transformed ? sqrt(o->to_world.m[0][i] * o->to_world.m[0][i] +
                                             o->to_world.m[1][i] * o->to_world.m[1][i] +
                                             o->to_world.m[2][i] * o->to_world.m[2][i])
                                      : 1.0;
            s = c < s ? c : s;
        }
        *width_px = 2.0 * o->r * s / zfar * cam->width / (2.0 * cam->tan_half_w);
    } else {
        double u[8], v[8], best = INFINITY;
        int k, a2, b2;
        for (k = 0; k < 8; k++) {
            double c[3], d[3], x, y, z;
            double bx = k & 1 ? o->q.x : o->p.x, by = k & 2 ? o->q.y : o->p.y, bz = k & 4 ? o->q.z : o->p.z;
            if (o->transformed)
                xf_corner(o, bx, by, bz, c);
            else {
                c[0] = bx;
                c[1] = by;
                c[2] = bz;
            }
            d[0] = c[0] - cam->eye.x;
            d[1] = c[1] - cam->eye.y;
            d[2] = c[2] - cam->eye.z;
            x = d[0] * cam->right.x + d[1] * cam->right.y + d[2] * cam->right.z;
            y = d[0] * cam->up.x + d[1] * cam->up.y + d[2] * cam->up.z;
            z = d[0] * cam->forward.x + d[1] * cam->forward.y + d[2] * cam->forward.z;
            if (!(z > 0))
                return 0;
            u[k] = x / z / cam->tan_half_w * 0.5 * cam->width;
            v[k] = y / z / cam->tan_half_h * 0.5 * cam->height;
        }
        for (a2 = 0; a2 < 8; a2++)
            for (b2 = a2 + 1; b2 < 8; b2++) {
                double ex = u[b2] - u[a2], ey = v[b2] - v[a2], len = sqrt(ex * ex + ey * ey);
                double lo2 = INFINITY, hi2 = -INFINITY;
                if (!(len > 1e-12))
                    continue;
                for (k = 0; k < 8; k++) {
                    double dist = ((u[k] - u[a2]) * ey - (v[k] - v[a2]) * ex) / len;
                    lo2 = dist < lo2 ? dist : lo2;
                    hi2 = dist > hi2 ? dist : hi2;
                }
                best = hi2 - lo2 < best ? hi2 - lo2 : best;
            }
        *width_px = best;
    }
    if (!isfinite(*width_px))
        *width_px = 0;
    return 1;
}

int dof__camera_candidates(const dof_scene *sc, const dof_camera *cam, double x0,
                           double y0, double x1, double y1, uint32_t *out, int cap)
{
    const accel *A = sc->accel;
    uint32_t stack[STACK];
    int sp = 0, n = 0;
    size_t k;
    double lens_reach = lens_reach_of(cam);
    if (!A)
        return -1;
    for (k = 0; k < A->n_unbounded; k++) {
        if (n >= cap)
            return -1;
        out[n++] = A->unbounded[k];
    }
    if (A->n_nodes)
        stack[sp++] = 0;
    while (sp > 0) {
        const node *nd = &A->nodes[stack[--sp]];
        if (!reaches(cam, nd->lo, nd->hi, x0, y0, x1, y1, lens_reach))
            continue;
        if (nd->count) {
            int i;
            for (i = 0; i < nd->count; i++) {
                if (n >= cap)
                    return -1;
                out[n++] = A->index[nd->first + (uint32_t)i];
            }
        } else {
            stack[sp++] = nd->first;
            stack[sp++] = (uint32_t)(nd - A->nodes) + 1;
        }
    }
    return n;
}
