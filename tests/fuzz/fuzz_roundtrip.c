/*
 * libFuzzer harness for round trips: an input that quatrot accepts,
 * rotated by q and then by the inverse of q, must come back as it was
 * (DESIGN.md section 4).  The format is chosen by content: "glTF" or a
 * '{' after blanks is glTF (qr_gltf_load, qr_gltf_rotate), "ply" is PLY
 * (qr_ply_process), anything else OBJ (qr_obj_process), the last two
 * through the passes of fuzz_stream.c.
 *
 * The rotations, each followed by its inverse: the identity; 90 degrees
 * about x, y and z and 180 degrees about z, all exact signed axis
 * permutations; 37 degrees about (1, 2, 3), a general rotation.  All
 * are about the origin: DESIGN.md states its bounds for that case.
 *
 * OBJ and PLY.  The identity gives the input back byte for byte.  After
 * a quarter turn and its inverse the output is the input byte for byte,
 * but that a '+' written before a number may be gone: a token is negated
 * textually, "+1" to "-1", and "-1" back to "1" (no spelling of -1 could
 * give "+1" back while "1" also comes back), and that in a PLY triple
 * with an integer property a zero may come back with the other sign (an
 * integer has no -0: ply.c makes such a triple's zeros +0).  After the
 * general rotation and its inverse every byte outside the rotated
 * numbers is the input's, and each component of each vector (OBJ v and
 * vn, the x y z and nx ny nz of PLY's vertex element) is within the
 * bound below of the input's.
 *
 * glTF.  The identity gives the file back byte for byte.  Otherwise the
 * output is loaded again, turned back, and loaded again; for every
 * POSITION, NORMAL and TANGENT accessor of every primitive and morph
 * target (sparse ones decoded, Draco and meshopt ones skipped) the
 * values are compared with the input's: after a quarter turn and back
 * bit for bit (the codes of quantized data may differ where they mean
 * one value, as -128 and -127 do; data widened to float is compared with
 * the float nearest the input's value), after the general rotation and
 * back within the bound, for float data.  Bake mode (with its carriers
 * and fallbacks the rotated vertex data is R v or v, the same in both
 * directions) and local mode; JSON numbers are rewritten by any rotation
 * and are not compared.
 *
 * The bound.  DESIGN.md section 4: each output component is within k ulp
 * of |p| of the exact rotation of the stored input p, k = 1 for float32
 * storage and 3 for double.  With p' = R p + e1 and p'' = R^-1 p' + e2:
 *
 *	|p''_i - p_i| <= |e1| + |c| + |e2_i|
 *	              <= sqrt(3) k1 ulp1(|p|) + |c| + k2 ulp2(|p'|)
 *
 * where c is what reading p' back changes: nothing when both passes
 * store one type (text is written as the shortest decimal that reads
 * back as the stored value), at most half a float ulp per component,
 * sqrt(3)/2 ulp_f32(|p'|) in all, when an OBJ vector is double in one
 * pass and float in the other (OBJ stores a vector as double when a
 * token has more than 9 significant digits).  A vector with a float
 * component takes the float terms.  Input values are read as the pass
 * stores them (float32 for a float vector).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_stream.h"
#include "numtext.h"
#include "quatrot/gltf.h"
#include "quatrot/gltf_rotate.h"

/* The rotation pairs, the identity first and the general one last. */
#define PAIRS		6
#define GENERAL		(PAIRS - 1)

static struct qr_rotation rot_there[PAIRS], rot_back[PAIRS];
static const char *const pair_name[PAIRS] = {
	"identity", "90 about x", "90 about y", "90 about z", "180 about z",
	"37 about (1, 2, 3)"
};

static const struct fz_format obj_format = {
	"obj", qr_obj_process, NULL, 1
};
static const struct fz_format ply_format = {
	"ply", qr_ply_process, NULL, 0
};

/* --- Bounds. --- */

/* The spacing of floats (mantissa bits bits, smallest tiny) at |x|. */
static double
ulp_at(double x, int bits, double tiny)
{
	int e;

	x = fabs(x);
	if (x == 0 || !isfinite(x))
		return tiny;
	(void)frexp(x, &e);
	x = ldexp(1, e - 1 - bits);
	return x > tiny ? x : tiny;
}

static double
ulp_f32(double x)
{
	return ulp_at(x, 23, 0x1p-149);
}

static double
ulp_f64(double x)
{
	return ulp_at(x, 52, 0x1p-1074);
}

/* The length of v, without overflow on the way. */
static double
norm3(const double v[3])
{
	double m = fmax(fabs(v[0]), fmax(fabs(v[1]), fabs(v[2])));

	if (m == 0 || !isfinite(m))
		return m;
	return m * sqrt((v[0] / m) * (v[0] / m) + (v[1] / m) * (v[1] / m) +
	    (v[2] / m) * (v[2] / m));
}

/*
 * The bound of the round trip for one vector: p the input, mid the first
 * pass's output, each pass float (1) or double (0); see the top.
 */
static double
bound(const double p[3], const double mid[3], int float1, int float2)
{
	double n = norm3(p), n2 = norm3(mid), b;

	b = sqrt(3) * (float1 ? ulp_f32(n) : 3 * ulp_f64(n));
	b += float2 ? ulp_f32(n2) : 3 * ulp_f64(n2);
	if (float1 != float2)
		b += sqrt(3) / 2 * ulp_f32(n2);
	return b;
}

/* Fails unless every component of back is within the bound of in's. */
static void
check_vector(const char *what, size_t index, const double in[3],
    const double mid[3], const double back[3], int float1, int float2)
{
	double b = bound(in, mid, float1, float2);
	int i;

	for (i = 0; i < 3; i++)
		if (!(fabs(back[i] - in[i]) <= b))
			fz_fail("%s: vector %zu component %d is %.17g after "
			    "37 degrees and back, %.17g before: off by %.3g, "
			    "bound %.3g (%s then %s)", what, index, i,
			    back[i], in[i], fabs(back[i] - in[i]), b,
			    float1 ? "float" : "double",
			    float2 ? "float" : "double");
}

/* --- Where the vectors of an OBJ or PLY file are. --- */

enum { V_F32, V_F64, V_TEXT };

/* A vector: its three components, as text tokens or binary values. */
struct vec_at {
	size_t	off[3];
	size_t	len[3];
	int	type[3];	/* V_F32, V_F64 (PLY), V_TEXT (OBJ) */
	int	text;		/* tokens, else binary values */
	int	swapped;	/* binary, the other byte order */
	int	integer;	/* PLY: a component is integer-typed */
	int	integral[3];	/* PLY: which */
};

/* A file's vectors, and their components' places in file order. */
struct vec_list {
	struct vec_at	*v;
	size_t		 n, cap;
	size_t		(*field)[2];	/* offset, length */
	size_t		 nfields, fcap;
};

static void
field_add(struct vec_list *l, size_t off, size_t len)
{
	if (l->nfields == l->fcap) {
		size_t cap = l->fcap == 0 ? 192 : 2 * l->fcap;
		size_t (*p)[2] = realloc(l->field, cap * sizeof(*p));

		if (p == NULL)
			fz_fail("out of memory in the harness");
		l->field = p;
		l->fcap = cap;
	}
	l->field[l->nfields][0] = off;
	l->field[l->nfields][1] = len;
	l->nfields++;
}

static void
vec_add(struct vec_list *l, const struct vec_at *v)
{
	if (l->n == l->cap) {
		size_t cap = l->cap == 0 ? 64 : 2 * l->cap;
		struct vec_at *p = realloc(l->v, cap * sizeof(*p));

		if (p == NULL)
			fz_fail("out of memory in the harness");
		l->v = p;
		l->cap = cap;
	}
	l->v[l->n++] = *v;
}

/* OBJ as obj.c splits it: blanks, and backslash-newline continuations. */
static int
obj_blank(uint8_t c)
{
	return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

static int
obj_continuation(const uint8_t *p, const uint8_t *end)
{
	return p < end && *p == '\\' && p + 1 < end && (p[1] == '\n' ||
	    (p[1] == '\r' && p + 2 < end && p[2] == '\n'));
}

static const uint8_t *
obj_skip_space(const uint8_t *p, const uint8_t *end)
{
	for (;;) {
		while (p < end && obj_blank(*p))
			p++;
		if (!obj_continuation(p, end))
			return p;
		p += p[1] == '\n' ? 2 : 3;
	}
}

static const uint8_t *
obj_token_end(const uint8_t *p, const uint8_t *end)
{
	while (p < end && !obj_blank(*p) && *p != '\n' &&
	    !obj_continuation(p, end))
		p++;
	return p;
}

/* The end of the statement at p: a newline no backslash continues. */
static const uint8_t *
obj_statement_end(const uint8_t *p, const uint8_t *end)
{
	for (;;) {
		const uint8_t *nl = memchr(p, '\n', (size_t)(end - p));

		if (nl == NULL)
			return end;
		if (!((nl > p && nl[-1] == '\\') ||
		    (nl - 1 > p && nl[-1] == '\r' && nl[-2] == '\\')))
			return nl + 1;
		p = nl + 1;
	}
}

/* The v and vn vectors of an OBJ file that qr_obj_process accepted. */
static int
obj_vectors(const uint8_t *data, size_t size, struct vec_list *l)
{
	const uint8_t *p = data, *end = data + size;

	l->n = l->nfields = 0;
	while (p < end) {
		const uint8_t *stop = obj_statement_end(p, end);
		const uint8_t *t = obj_skip_space(p, stop);
		struct vec_at v;
		size_t skip = 0;
		int i;

		if (t < stop && *t == 'v') {
			if (t + 1 < stop && (obj_blank(t[1]) || t[1] == '\\'))
				skip = 1;
			else if (t + 2 < stop && t[1] == 'n' &&
			    (obj_blank(t[2]) || t[2] == '\\'))
				skip = 2;
		}
		if (skip > 0) {
			t += skip;
			for (i = 0; i < 3; i++) {
				t = obj_skip_space(t, stop);
				v.off[i] = (size_t)(t - data);
				t = obj_token_end(t, stop);
				v.len[i] = (size_t)(t - data) - v.off[i];
				v.type[i] = V_TEXT;
				if (v.len[i] == 0)
					return 0;
				field_add(l, v.off[i], v.len[i]);
			}
			v.text = 1;
			v.swapped = 0;
			v.integer = 0;
			vec_add(l, &v);
		}
		p = stop;
	}
	return 1;
}

/* PLY as src/stream/ply*.c read it; only what finding the vectors needs. */
static int
ply_space(uint8_t c)
{
	return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' ||
	    c == '\v';
}

#define PLY_PROPS	64
#define PLY_ELEMS	16

struct ply_prop {
	size_t	size, count_size;	/* count_size 0: a scalar */
	int	fl, count_signed;
	int	slot;			/* 0-2 x y z, 3-5 normal, else -1 */
};

struct ply_elem {
	uint64_t	count;
	int		vertex;
	size_t		nprops;
	struct ply_prop	props[PLY_PROPS];
};

struct ply_head {
	int		format;		/* 0 ascii, 1 LE, 2 BE */
	size_t		nelems;
	struct ply_elem	elems[PLY_ELEMS];
	size_t		body;
};

/* The slot of a vertex property name, or -1. */
static int
ply_slot(const uint8_t *w, size_t n)
{
	static const char *const names[] = {
		"x", "y", "z", "nx", "ny", "nz", "normal_x", "normal_y",
		"normal_z"
	};
	int i;

	for (i = 0; i < 9; i++)
		if (fz_is_word(w, n, names[i]))
			return i < 6 ? i : i - 3;
	return -1;
}

/* Reads a header ply_header.c accepted; 0 where it is beyond this reader. */
static int
ply_header(const uint8_t *data, size_t size, struct ply_head *h)
{
	size_t at = 0;

	memset(h, 0, sizeof(*h));
	while (at < size) {
		const uint8_t *w[6];
		size_t wl[6], n = 0, eol = at, i = at;

		while (eol < size && data[eol] != '\n' && data[eol] != '\r')
			eol++;
		while (i < eol && n < 6) {
			while (i < eol && ply_space(data[i]))
				i++;
			if (i == eol)
				break;
			w[n] = data + i;
			while (i < eol && !ply_space(data[i]))
				i++;
			wl[n] = (size_t)(data + i - w[n]);
			n++;
		}
		if (n == 1 && fz_is_word(w[0], wl[0], "end_header")) {
			if (eol < size && data[eol] == '\r') {
				eol++;
				if (eol < size && data[eol] == '\n' &&
				    !(data[3] == '\r' && data[4] != '\n'))
					eol++;
			} else if (eol < size && data[eol] == '\n') {
				eol++;
			}
			h->body = eol;
			return 1;
		}
		if (n == 3 && fz_is_word(w[0], wl[0], "format")) {
			h->format = fz_is_word(w[1], wl[1], "ascii") ? 0 :
			    fz_is_word(w[1], wl[1], "binary_little_endian") ?
			    1 : 2;
		} else if (n == 3 && fz_is_word(w[0], wl[0], "element")) {
			struct ply_elem *e;
			uint64_t c = 0;

			if (h->nelems == PLY_ELEMS)
				return 0;
			for (i = 0; i < wl[2]; i++)
				c = c * 10 + (uint64_t)(w[2][i] - '0');
			e = &h->elems[h->nelems++];
			e->count = c;
			e->vertex = fz_is_word(w[1], wl[1], "vertex");
			e->nprops = 0;
		} else if (n >= 3 && fz_is_word(w[0], wl[0], "property") &&
		    h->nelems > 0) {
			struct ply_elem *e = &h->elems[h->nelems - 1];
			struct ply_prop *p;
			int cf;

			if (e->nprops == PLY_PROPS)
				return 0;
			p = &e->props[e->nprops++];
			memset(p, 0, sizeof(*p));
			p->slot = -1;
			if (n == 5 && fz_is_word(w[1], wl[1], "list")) {
				p->count_size = fz_ply_type(w[2], wl[2], &cf);
				p->count_signed = w[2][0] != 'u';
				p->size = fz_ply_type(w[3], wl[3], &p->fl);
			} else {
				p->size = fz_ply_type(w[1], wl[1], &p->fl);
				p->slot = ply_slot(w[2], wl[2]);
			}
		}
		at = eol;
		if (at < size && data[at] == '\r')
			at++;
		if (at < size && data[at] == '\n')
			at++;
	}
	return 0;
}

/* An unsigned binary list count of n bytes at p. */
static int
read_count(const uint8_t *p, size_t n, int big, int is_signed, uint64_t *out)
{
	uint64_t v = 0;
	size_t i;

	for (i = 0; i < n; i++)
		v |= (uint64_t)p[big ? n - 1 - i : i] << (8 * i);
	if (is_signed && n < 8 && (v >> (8 * n - 1)) != 0)
		return 0;
	*out = v;
	return 1;
}

/*
 * Steps over one property of a record at *at: its token(s) in ASCII, its
 * bytes in binary.  *off and *len are where a scalar is.  0 where the
 * body is beyond this reader.
 */
static int
ply_property(const uint8_t *data, size_t size, int format,
    const struct ply_prop *p, size_t *at, size_t *off, size_t *len)
{
	uint64_t items = 1, c;
	struct qr_num num;

	if (format != 0) {
		if (p->count_size > 0) {
			if (size - *at < p->count_size || !read_count(data +
			    *at, p->count_size, format == 2, p->count_signed,
			    &c) || c > (size - *at - p->count_size) / p->size)
				return 0;
			*at += p->count_size + c * p->size;
			return 1;
		}
		if (size - *at < p->size)
			return 0;
		*off = *at;
		*len = p->size;
		*at += p->size;
		return 1;
	}
	if (p->count_size > 0) {
		while (*at < size && ply_space(data[*at]))
			(*at)++;
		if (!qr_num_scan((const char *)data + *at,
		    (const char *)data + size, 1, &num) || num.value < 0 ||
		    num.value > 1e9)
			return 0;
		items = (uint64_t)num.value;
		*at += num.length;
	}
	for (c = 0; c < items; c++) {
		while (*at < size && ply_space(data[*at]))
			(*at)++;
		*off = *at;
		while (*at < size && !ply_space(data[*at]))
			(*at)++;
		*len = *at - *off;
		if (*len == 0)
			return 0;
	}
	return 1;
}

/*
 * The x y z and normal vectors of the last vertex element (the one ply.c
 * rotates) of a PLY file that qr_ply_process accepted; 0 where this
 * reader cannot follow it.
 */
static int
ply_vectors(const uint8_t *data, size_t size, struct vec_list *l)
{
	struct ply_head h;
	size_t at, e, last = PLY_ELEMS, k, j, off = 0, len = 0;
	uint64_t r;

	l->n = l->nfields = 0;
	if (!ply_header(data, size, &h))
		return 0;
	for (e = 0; e < h.nelems; e++)
		if (h.elems[e].vertex)
			last = e;
	at = h.body;
	for (e = 0; e < h.nelems; e++) {
		const struct ply_elem *el = &h.elems[e];

		for (r = 0; r < el->count; r++) {
			struct vec_at v[2];
			int found[2] = { 0, 0 };

			for (k = 0; k < el->nprops; k++) {
				const struct ply_prop *p = &el->props[k];
				int i = p->slot % 3;

				if (!ply_property(data, size, h.format, p, &at,
				    &off, &len))
					return 0;
				if (e != last || p->slot < 0 ||
				    p->count_size > 0)
					continue;
				j = (size_t)p->slot / 3;
				v[j].off[i] = off;
				v[j].len[i] = len;
				v[j].type[i] = p->fl == 2 ? V_F64 : V_F32;
				v[j].text = h.format == 0;
				v[j].swapped = h.format == 2;
				if (!(found[j] & 7))
					v[j].integer = 0;
				v[j].integer |= p->fl == 0;
				v[j].integral[i] = p->fl == 0;
				found[j] |= 1 << i;
				field_add(l, off, len);
			}
			for (j = 0; j < 2; j++)
				if (found[j] == 7)
					vec_add(l, &v[j]);
		}
	}
	return 1;
}

/* --- Reading the components. --- */

/* Component i of v in data, and whether it is stored as a float. */
static double
component(const uint8_t *data, const struct vec_at *v, int i, int *is_float)
{
	const uint8_t *p = data + v->off[i];
	uint8_t b[8];
	size_t n = v->len[i], k;
	struct qr_num num;

	if (v->text) {
		/* Text: as the token's storage; OBJ says so by its digits. */
		if (!qr_num_scan((const char *)p, (const char *)p + n, 1, &num))
			fz_fail("a rotated component is not a number");
		*is_float = v->type[i] == V_F32 ||
		    (v->type[i] == V_TEXT && num.digits <= 9);
		return *is_float ? (double)num.value_f32 : num.value;
	}
	for (k = 0; k < n; k++)
		b[k] = p[v->swapped ? n - 1 - k : k];
	*is_float = n == 4;
	if (n == 4) {
		float f;

		memcpy(&f, b, 4);
		return f;
	} else {
		double d;

		memcpy(&d, b, 8);
		return d;
	}
}

/* The three components; whether any is stored as a float. */
static int
components(const uint8_t *data, const struct vec_at *v, double out[3])
{
	int i, fl, any = 0;

	for (i = 0; i < 3; i++) {
		out[i] = component(data, v, i, &fl);
		any |= fl;
	}
	return any;
}

/*
 * An OBJ vector as a pass stores it: float unless one of its tokens has
 * more than 9 digits, or a token overflows a float (obj.c then widens);
 * as_float -1 decides so, 0 or 1 reads it as that.  Returns whether it
 * was read as float.
 */
static int
obj_read(const uint8_t *data, const struct vec_at *v, int as_float,
    double out[3])
{
	struct qr_num num[3];
	int i, fl = 1;

	for (i = 0; i < 3; i++) {
		const char *p = (const char *)data + v->off[i];

		if (!qr_num_scan(p, p + v->len[i], 1, &num[i]))
			fz_fail("a rotated component is not a number");
		fl &= num[i].digits <= 9 && isfinite(num[i].value_f32);
	}
	if (as_float >= 0)
		fl = as_float;
	for (i = 0; i < 3; i++)
		out[i] = fl ? (double)num[i].value_f32 : num[i].value;
	return fl;
}

/* --- OBJ and PLY round trips. --- */

/* Whether out is in with some of its '+' bytes left out. */
static int
same_but_plus(const uint8_t *in, size_t inlen, const uint8_t *out,
    size_t outlen)
{
	size_t i = 0, j = 0;

	while (i < inlen) {
		if (j < outlen && in[i] == out[j]) {
			i++;
			j++;
		} else if (in[i] == '+') {
			i++;
		} else {
			return 0;
		}
	}
	return j == outlen;
}

/* Whether the bytes outside the fields of a (in in) and b (in out) agree. */
static int
same_outside(const struct vec_list *a, const uint8_t *in, size_t inlen,
    const struct vec_list *b, const uint8_t *out, size_t outlen)
{
	size_t k, pa = 0, pb = 0;

	if (a->nfields != b->nfields)
		return 0;
	for (k = 0; k < a->nfields; k++) {
		if (a->field[k][0] < pa || b->field[k][0] < pb ||
		    !fz_same_bytes(in + pa, a->field[k][0] - pa, out + pb,
		    b->field[k][0] - pb))
			return 0;
		pa = a->field[k][0] + a->field[k][1];
		pb = b->field[k][0] + b->field[k][1];
	}
	return fz_same_bytes(in + pa, inlen - pa, out + pb, outlen - pb);
}

/*
 * Whether the component at p (len bytes; text, or binary integral or
 * floating) is a zero of either sign.
 */
static int
is_zero(const uint8_t *p, size_t len, int text, int integral)
{
	struct qr_num num;
	size_t i;

	if (text)
		return qr_num_scan((const char *)p, (const char *)p + len, 1,
		    &num) && num.value == 0;
	for (i = 0; i < len; i++)
		if ((p[i] & 0x7f) != 0 || (p[i] != 0 && (integral ||
		    (i != 0 && i + 1 != len))))
			return 0;
	return 1;
}

/*
 * PLY, a quarter turn and back: the input but that a zero of a triple
 * with an integer property may have lost or gained its sign, as a -0
 * stored in an integer property (which has none) does; ply.c makes such
 * a triple's zeros +0.
 */
static int
same_but_zero_signs(const uint8_t *in, size_t inlen, const uint8_t *out,
    size_t outlen)
{
	static struct vec_list a, b;
	size_t k;
	int i;

	if (!ply_vectors(in, inlen, &a) || !ply_vectors(out, outlen, &b) ||
	    a.n != b.n || !same_outside(&a, in, inlen, &b, out, outlen))
		return 0;
	for (k = 0; k < a.n; k++)
		for (i = 0; i < 3; i++) {
			const struct vec_at *va = &a.v[k], *vb = &b.v[k];

			if (fz_same_bytes(in + va->off[i], va->len[i],
			    out + vb->off[i], vb->len[i]))
				continue;
			if (!va->integer || !is_zero(in + va->off[i],
			    va->len[i], va->text, va->integral[i]) ||
			    !is_zero(out + vb->off[i], vb->len[i], vb->text,
			    vb->integral[i]))
				return 0;
		}
	return 1;
}

/*
 * After the general rotation and back: the bytes between the vectors'
 * components are the input's, and each vector is within the bound.
 */
static void
compare_general(const struct fz_format *f, const uint8_t *in, size_t inlen,
    const struct fz_bytes *mid, const struct fz_bytes *back)
{
	static struct vec_list a, m, b;
	size_t k;
	int ok;

	/* Nothing to compare (and no pointer to walk from). */
	if (inlen == 0)
		return;
	if (f->text_only)
		ok = obj_vectors(in, inlen, &a) &&
		    obj_vectors(mid->p, mid->len, &m) &&
		    obj_vectors(back->p, back->len, &b);
	else
		ok = ply_vectors(in, inlen, &a) &&
		    ply_vectors(mid->p, mid->len, &m) &&
		    ply_vectors(back->p, back->len, &b);
	if (!ok)
		return;
	if (a.n != m.n || a.n != b.n || !same_outside(&a, in, inlen, &b,
	    back->p, back->len))
		fz_fail("%s: after 37 degrees and back the bytes outside the "
		    "rotated numbers differ (%zu vectors, %zu after 37 "
		    "degrees, %zu after it and back)", f->name, a.n, m.n,
		    b.n);
	for (k = 0; k < a.n; k++) {
		double vin[3], vmid[3], vback[3];
		int f1, f2;

		if (f->text_only) {
			f1 = obj_read(in, &a.v[k], -1, vin);
			f2 = obj_read(mid->p, &m.v[k], -1, vmid);
			/* Written by the second pass as it stores it. */
			(void)obj_read(back->p, &b.v[k], f2, vback);
		} else {
			f1 = f2 = components(in, &a.v[k], vin);
			(void)components(mid->p, &m.v[k], vmid);
			(void)components(back->p, &b.v[k], vback);
		}
		check_vector(f->name, k, vin, vmid, vback, f1, f2);
	}
}

static void
stream_round_trips(const struct fz_format *f, const uint8_t *data,
    size_t size)
{
	static struct fz_bytes mid, back;
	struct qr_job job;
	qr_status st;
	int whole, k;

	for (k = 0; k < PAIRS; k++) {
		st = fz_stream_pass(f, "there", data, size, &rot_there[k], 0,
		    &job, &mid, &whole);
		if (st != QR_OK || !whole)
			continue;
		if (k == 0) {
			if (!fz_same_bytes(mid.p, mid.len, data, size))
				fz_fail("%s: the identity changed the input",
				    f->name);
			continue;
		}
		st = fz_stream_pass(f, "back", mid.p, mid.len, &rot_back[k],
		    0, &job, &back, &whole);
		if (st != QR_OK)
			fz_fail("%s: the output of %s does not turn back: "
			    "status %d: %s", f->name, pair_name[k], (int)st,
			    job.diag.msg);
		if (!whole)
			continue;
		if (k != GENERAL) {
			if (!same_but_plus(data, size, back.p, back.len) &&
			    (f->text_only || !same_but_zero_signs(data, size,
			    back.p, back.len)))
				fz_fail("%s: %s and back is not the input "
				    "(%zu bytes to %zu, from byte %zu)",
				    f->name, pair_name[k], size, back.len,
				    fz_first_difference(data, size, back.p,
				    back.len));
			continue;
		}
		compare_general(f, data, size, &mid, &back);
	}
}

/* --- glTF round trips. --- */

/* The output's first file, laid end to end in out. */
static void
gather(const struct qr_gltf_output *out, struct fz_bytes *into)
{
	size_t p;

	fz_bytes_reset(into);
	if (out->file_count < 1)
		fz_fail("a glTF rotation succeeded with no output");
	for (p = 0; p < out->files[0].piece_count; p++)
		fz_bytes_put(into, out->files[0].pieces[p].data,
		    out->files[0].pieces[p].len);
}

/*
 * Loads a copy of data[0, size) and rotates it in mode; the output goes
 * to into.  Returns the status; when the load fails, *loaded is 0.
 */
static qr_status
gltf_pass(const uint8_t *data, size_t size, const struct qr_rotation *rot,
    enum qr_gltf_mode mode, struct fz_bytes *into, int *loaded)
{
	struct qr_gltf_request req;
	struct qr_gltf_output out;
	struct qr_diag diag;
	struct qr_gltf *g = NULL;
	unsigned char *buf = malloc(size > 0 ? size : 1);
	qr_status st;

	if (buf == NULL)
		fz_fail("out of memory for a copy of %zu bytes", size);
	memcpy(buf, data, size);
	memset(&diag, 0, sizeof(diag));
	*loaded = qr_gltf_load(buf, size, NULL, NULL, &g, &diag) == QR_OK;
	if (!*loaded) {
		free(buf);
		return QR_ERR_PARSE;
	}
	memset(&req, 0, sizeof(req));
	req.mode = mode;
	req.container = QR_GLTF_KEEP;
	memset(&out, 0, sizeof(out));
	st = qr_gltf_rotate(g, buf, size, rot, &req, &out, &diag);
	if (st == QR_OK)
		gather(&out, into);
	qr_gltf_output_free(&out);
	qr_gltf_free(g);
	free(buf);
	return st;
}

/* An accessor's values, decoded to double, sparse entries applied. */
struct values {
	double		*v;
	uint64_t	 count;
	uint32_t	 comps;
	uint32_t	 type;		/* component type */
	int		 normalized;
};

/* One component as glTF 2.0 says it decodes. */
static double
decode(const unsigned char *p, uint32_t type, int normalized)
{
	float f;

	switch (type) {
	case 5120:
		return normalized ? fmax((int8_t)p[0] / 127.0, -1) :
		    (int8_t)p[0];
	case 5121:
		return normalized ? p[0] / 255.0 : p[0];
	case 5122: {
		int16_t v;

		memcpy(&v, p, 2);
		return normalized ? fmax(v / 32767.0, -1) : v;
	}
	case 5123: {
		uint16_t v;

		memcpy(&v, p, 2);
		return normalized ? v / 65535.0 : v;
	}
	case 5125: {
		uint32_t v;

		memcpy(&v, p, 4);
		return v;
	}
	default:
		memcpy(&f, p, 4);
		return f;
	}
}

/* Reads accessor a of g into out; 0 when its data is not at hand. */
static int
read_values(const struct qr_gltf *g, uint32_t a, struct values *out)
{
	struct qr_gltf_accessor_info info;
	uint64_t i, s;
	uint32_t c, comps;

	if (qr_gltf_accessor(g, a, &info) != QR_OK || info.data == NULL ||
	    info.components > 4 || (info.sparse_count > 0 &&
	    (info.sparse_indices == NULL || info.sparse_values == NULL)))
		return 0;
	comps = info.components;
	out->count = info.count;
	out->comps = comps;
	out->type = info.component_type;
	out->normalized = info.normalized;
	out->v = realloc(out->v, info.count * comps * sizeof(double));
	if (out->v == NULL)
		fz_fail("out of memory for %llu values",
		    (unsigned long long)info.count);
	for (i = 0; i < info.count; i++)
		for (c = 0; c < comps; c++)
			out->v[i * comps + c] = decode(info.data + i *
			    info.stride + c * info.component_size,
			    info.component_type, info.normalized);
	for (s = 0; s < info.sparse_count; s++) {
		const unsigned char *ip = info.sparse_indices;
		uint64_t at;

		at = info.sparse_index_type == 5121 ? ip[s] :
		    info.sparse_index_type == 5123 ?
		    (uint64_t)(ip[2 * s] | ip[2 * s + 1] << 8) :
		    (uint64_t)ip[4 * s] | (uint64_t)ip[4 * s + 1] << 8 |
		    (uint64_t)ip[4 * s + 2] << 16 |
		    (uint64_t)ip[4 * s + 3] << 24;
		for (c = 0; c < comps && at < info.count; c++)
			out->v[at * comps + c] = decode(info.sparse_values +
			    (s * comps + c) * info.component_size,
			    info.component_type, info.normalized);
	}
	return 1;
}

/* Whether two doubles holding floats have the same bits. */
static int
same_float(double a, double b)
{
	float fa = (float)a, fb = (float)b;

	return memcmp(&fa, &fb, sizeof(fa)) == 0;
}

/*
 * Compares one attribute's values after a round trip: exactly after a
 * quarter turn, within the bound after the general rotation (float data,
 * xyz only; a TANGENT's w is kept as stored).
 */
static void
compare_values(const char *what, int general, const struct values *in,
    const struct values *mid, const struct values *back)
{
	uint64_t i;
	uint32_t c;

	if (in->count != back->count || in->comps != back->comps ||
	    in->comps < 3)
		fz_fail("%s: %llu x %u values became %llu x %u", what,
		    (unsigned long long)in->count, in->comps,
		    (unsigned long long)back->count, back->comps);
	for (i = 0; i < in->count; i++) {
		const double *a = in->v + i * in->comps;
		const double *b = back->v + i * back->comps;

		if (general) {
			if (in->type != 5126 || back->type != 5126 ||
			    mid == NULL || mid->type != 5126 ||
			    mid->count != in->count)
				return;
			check_vector(what, i, a, mid->v + i * mid->comps, b,
			    1, 1);
			for (c = 3; c < in->comps; c++)
				if (!same_float(a[c], b[c]))
					fz_fail("%s: element %llu component %u "
					    "kept: %.9g became %.9g", what,
					    (unsigned long long)i, c, a[c],
					    b[c]);
			continue;
		}
		for (c = 0; c < in->comps; c++) {
			int ok;

			if (in->type == 5126 && back->type == 5126)
				ok = same_float(a[c], b[c]);
			else if (back->type == 5126)
				ok = same_float(a[c], b[c]) ||
				    (float)a[c] == (float)b[c];
			else
				ok = a[c] == b[c];
			if (!ok)
				fz_fail("%s: element %llu component %u: %.17g "
				    "after a quarter turn and back, %.17g "
				    "before", what, (unsigned long long)i, c,
				    b[c], a[c]);
		}
	}
}

/*
 * Compares attribute semantic of target t (-1: the primitive itself) of
 * primitive (m, p) between in and back (mid gives the bound its |p'|).
 */
static void
compare_attribute(const struct qr_gltf *in, const struct qr_gltf *mid,
    const struct qr_gltf *back, size_t m, size_t p, int64_t t,
    const char *semantic, int general)
{
	static struct values va, vm, vb;
	int64_t a = qr_gltf_find_attribute(in, m, p, t, semantic);
	int64_t b = qr_gltf_find_attribute(back, m, p, t, semantic);
	int64_t c = qr_gltf_find_attribute(mid, m, p, t, semantic);
	char what[96];

	if (a < 0 || b < 0 || !read_values(in, (uint32_t)a, &va) ||
	    !read_values(back, (uint32_t)b, &vb))
		return;
	snprintf(what, sizeof(what), "glTF mesh %zu primitive %zu target "
	    "%lld %s", m, p, (long long)t, semantic);
	compare_values(what, general, &va, c >= 0 && read_values(mid,
	    (uint32_t)c, &vm) ? &vm : NULL, &vb);
}

/*
 * Compares the rotated attributes of every primitive and morph target
 * of in with those of back.
 */
static void
compare_gltf(const struct qr_gltf *in, const struct qr_gltf *mid,
    const struct qr_gltf *back, int general)
{
	static const char *const semantics[] = {
		"POSITION", "NORMAL", "TANGENT"
	};
	size_t m, p, s, nm = qr_gltf_count(in, QR_GLTF_MESHES);

	if (qr_gltf_count(back, QR_GLTF_MESHES) != nm)
		fz_fail("glTF: %zu meshes became %zu", nm,
		    qr_gltf_count(back, QR_GLTF_MESHES));
	for (m = 0; m < nm; m++) {
		size_t np = qr_gltf_primitive_count(in, m);

		if (qr_gltf_primitive_count(back, m) != np)
			fz_fail("glTF: mesh %zu: %zu primitives became %zu", m,
			    np, qr_gltf_primitive_count(back, m));
		for (p = 0; p < np; p++) {
			struct qr_gltf_primitive_info pi;
			int64_t t;

			if (qr_gltf_primitive(in, m, p, &pi) != QR_OK)
				continue;
			for (t = -1; t < (int64_t)pi.target_count; t++)
				for (s = 0; s < 3; s++)
					compare_attribute(in, mid, back, m, p,
					    t, semantics[s], general);
		}
	}
}

/* Loads bytes, kept by the caller until qr_gltf_free; they must load. */
static struct qr_gltf *
gltf_open(const uint8_t *bytes, size_t len, const char *what, int k)
{
	struct qr_diag diag;
	struct qr_gltf *g = NULL;

	memset(&diag, 0, sizeof(diag));
	if (qr_gltf_load(bytes, len, NULL, NULL, &g, &diag) != QR_OK)
		fz_fail("glTF: the output of %s%s does not load: %.400s",
		    pair_name[k], what, diag.msg);
	return g;
}

static void
gltf_round_trips(const uint8_t *data, size_t size)
{
	static const enum qr_gltf_mode modes[] = {
		QR_GLTF_BAKE, QR_GLTF_LOCAL
	};
	static const char *const mode_name[] = { "bake", "local" };
	static struct fz_bytes mid, back;
	struct qr_gltf *gi, *gm, *gb;
	size_t m;
	int k, loaded;
	qr_status st;

	for (m = 0; m < sizeof(modes) / sizeof(modes[0]); m++)
		for (k = 0; k < PAIRS; k++) {
			st = gltf_pass(data, size, &rot_there[k], modes[m],
			    &mid, &loaded);
			if (!loaded)
				return;
			if (st != QR_OK)
				continue;
			if (k == 0) {
				if (!fz_same_bytes(mid.p, mid.len, data,
				    size))
					fz_fail("glTF: the identity changed "
					    "the file");
				continue;
			}
			st = gltf_pass(mid.p, mid.len, &rot_back[k],
			    modes[m], &back, &loaded);
			if (!loaded)
				(void)gltf_open(mid.p, mid.len, "", k);
			if (st != QR_OK)
				fz_fail("glTF: the output of %s (%s mode) does "
				    "not turn back: status %d", pair_name[k],
				    mode_name[m], (int)st);
			gi = gltf_open(data, size, " (its input)", k);
			gm = gltf_open(mid.p, mid.len, "", k);
			gb = gltf_open(back.p, back.len, " and back", k);
			compare_gltf(gi, gm, gb, k == GENERAL);
			qr_gltf_free(gb);
			qr_gltf_free(gm);
			qr_gltf_free(gi);
		}
}

/* --- The harness. --- */

int	LLVMFuzzerInitialize(int *, char ***);
int	LLVMFuzzerTestOneInput(const uint8_t *, size_t);

int
LLVMFuzzerInitialize(int *argc, char ***argv)
{
	static const double axes[PAIRS][4] = {
		{ 0, 0, 1, 0 }, { 1, 0, 0, 90 }, { 0, 1, 0, 90 },
		{ 0, 0, 1, 90 }, { 0, 0, 1, 180 }, { 1, 2, 3, 37 }
	};
	int k;

	(void)argc;
	(void)argv;
	fz_stream_init();
	for (k = 0; k < PAIRS; k++) {
		fz_make_rotation(axes[k][0], axes[k][1], axes[k][2],
		    axes[k][3], NULL, &rot_there[k]);
		fz_make_rotation(axes[k][0], axes[k][1], axes[k][2],
		    -axes[k][3], NULL, &rot_back[k]);
		if ((k == 0) != rot_there[k].is_identity ||
		    (k != GENERAL) != rot_there[k].is_permutation ||
		    (k != GENERAL) != rot_back[k].is_permutation)
			fz_fail("the fixed rotations are not what the harness "
			    "expects");
	}
	return 0;
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	size_t i = 0;

	if (size > FZ_MAX_INPUT)
		return 0;
	while (i < size && ply_space(data[i]))
		i++;
	if ((size >= 4 && memcmp(data, "glTF", 4) == 0) ||
	    (i < size && data[i] == '{'))
		gltf_round_trips(data, size);
	else if (size >= 3 && memcmp(data, "ply", 3) == 0)
		stream_round_trips(&ply_format, data, size);
	else
		stream_round_trips(&obj_format, data, size);
	return 0;
}
