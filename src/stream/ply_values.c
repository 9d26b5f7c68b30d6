/*
 * Binary PLY values: the table of property types, and one value read as
 * a double, checked against a type, or stored in either byte order.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "ply_internal.h"

const struct ply_type_info ply_types[T_NONE] = {
	{ "char", "int8", 1 }, { "uchar", "uint8", 1 },
	{ "short", "int16", 2 }, { "ushort", "uint16", 2 },
	{ "int", "int32", 4 }, { "uint", "uint32", 4 },
	{ "float", "float32", 4 }, { "double", "float64", 8 }
};

static void
swap_bytes(unsigned char *p, size_t n)
{
	size_t i;

	for (i = 0; i < n / 2; i++) {
		unsigned char t = p[i];

		p[i] = p[n - 1 - i];
		p[n - 1 - i] = t;
	}
}

double
ply_load(const unsigned char *p, enum ply_type t, int swap)
{
	unsigned char b[8];
	size_t n = ply_types[t].size;

	memcpy(b, p, n);
	if (swap)
		swap_bytes(b, n);
	switch (t) {
	case T_INT8: { int8_t v; memcpy(&v, b, 1); return v; }
	case T_UINT8: { uint8_t v; memcpy(&v, b, 1); return v; }
	case T_INT16: { int16_t v; memcpy(&v, b, 2); return v; }
	case T_UINT16: { uint16_t v; memcpy(&v, b, 2); return v; }
	case T_INT32: { int32_t v; memcpy(&v, b, 4); return v; }
	case T_UINT32: { uint32_t v; memcpy(&v, b, 4); return v; }
	case T_FLOAT32: { float v; memcpy(&v, b, 4); return v; }
	case T_FLOAT64: { double v; memcpy(&v, b, 8); return v; }
	case T_NONE: break;
	}
	return 0;
}

int
ply_fits(double v, enum ply_type t)
{
	double lo, hi;

	if (!isfinite(v))
		return 0;
	if (t == T_FLOAT64)
		return 1;
	/* Below FLT_MAX and half its ulp, v rounds to a finite float. */
	if (t == T_FLOAT32)
		return fabs(v) < 0x1.ffffffp127;
	ply_int_range(t, &lo, &hi);
	return v == nearbyint(v) && v >= lo && v <= hi;
}

void
ply_store(unsigned char *p, enum ply_type t, double v, int swap)
{
	unsigned char b[8];
	size_t n = ply_types[t].size;

	switch (t) {
	case T_INT8: { int8_t x = (int8_t)v; memcpy(b, &x, 1); break; }
	case T_UINT8: { uint8_t x = (uint8_t)v; memcpy(b, &x, 1); break; }
	case T_INT16: { int16_t x = (int16_t)v; memcpy(b, &x, 2); break; }
	case T_UINT16: { uint16_t x = (uint16_t)v; memcpy(b, &x, 2); break; }
	case T_INT32: { int32_t x = (int32_t)v; memcpy(b, &x, 4); break; }
	case T_UINT32: { uint32_t x = (uint32_t)v; memcpy(b, &x, 4); break; }
	case T_FLOAT32: { float x = (float)v; memcpy(b, &x, 4); break; }
	case T_FLOAT64: memcpy(b, &v, 8); break;
	case T_NONE: return;
	}
	if (swap)
		swap_bytes(b, n);
	memcpy(p, b, n);
}
