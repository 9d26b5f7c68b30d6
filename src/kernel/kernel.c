/*
 * Choosing a kernel, and qr_rotate, which sends each run of vectors down
 * the cheapest exact path: nothing for the identity, data movement for a
 * signed permutation, and otherwise the active kernel.  Its packed
 * routines take host-order floats at stride 12 and doubles at stride 24,
 * its strided routine (where it has one) host-order floats at any other
 * stride, and everything else (byte-swapped data, doubles at other
 * strides) goes through the packed routine on blocks copied into a
 * scratch buffer.  The scalar reference finishes the tails the SIMD
 * routines leave, and does everything when it is the active kernel.
 */
#include <string.h>

#include "kernel_impl.h"

#if !defined(QR_SCALAR_ONLY) && defined(__x86_64__)
#define QR_HAVE_X86_KERNELS 1
#endif

static const char *const kernel_names[QR_KERNEL_COUNT] = {
	"auto", "scalar", "sse2", "avx2", "avx512"
};

/* AUTO until the first selection; ops is NULL for the scalar reference. */
static enum qr_kernel active_kernel = QR_KERNEL_AUTO;
static const struct qr_kernel_ops *active_ops;

const char *
qr_kernel_name(enum qr_kernel k)
{
	if ((unsigned int)k >= QR_KERNEL_COUNT)
		return "unknown";
	return kernel_names[k];
}

qr_status
qr_kernel_from_name(const char *name, enum qr_kernel *out)
{
	unsigned int k;

	if (name == NULL)
		return QR_ERR_USAGE;
	for (k = 0; k < QR_KERNEL_COUNT; k++) {
		if (strcmp(name, kernel_names[k]) == 0) {
			*out = (enum qr_kernel)k;
			return QR_OK;
		}
	}
	return QR_ERR_USAGE;
}

/*
 * Whether the CPU runs the given instruction set.  GCC's (and clang's)
 * __builtin_cpu_supports reports AVX2 and the AVX-512 subsets only when
 * XCR0 says the OS saves the YMM, or opmask and ZMM, state: libgcc's
 * cpu indicator checks XGETBV itself, so no separate check is needed.
 */
int
qr_kernel_available(enum qr_kernel k)
{
	switch (k) {
	case QR_KERNEL_AUTO:
	case QR_KERNEL_SCALAR:
		return 1;
	case QR_KERNEL_SSE2:
#ifdef QR_HAVE_X86_KERNELS
		__builtin_cpu_init();
		return __builtin_cpu_supports("sse2");
#else
		return 0;
#endif
	case QR_KERNEL_AVX2:
#ifdef QR_HAVE_X86_KERNELS
		__builtin_cpu_init();
		return __builtin_cpu_supports("avx2");
#else
		return 0;
#endif
	case QR_KERNEL_AVX512:
#ifdef QR_HAVE_X86_KERNELS
		__builtin_cpu_init();
		return __builtin_cpu_supports("avx512f") &&
		    __builtin_cpu_supports("avx512vl") &&
		    __builtin_cpu_supports("avx512dq");
#else
		return 0;
#endif
	case QR_KERNEL_COUNT:
		break;
	}
	return 0;
}

qr_status
qr_kernel_select(enum qr_kernel k)
{
	const struct qr_kernel_ops *ops = NULL;

	if (k == QR_KERNEL_AUTO) {
		k = QR_KERNEL_SCALAR;
		if (qr_kernel_available(QR_KERNEL_AVX512))
			k = QR_KERNEL_AVX512;
		else if (qr_kernel_available(QR_KERNEL_AVX2))
			k = QR_KERNEL_AVX2;
		else if (qr_kernel_available(QR_KERNEL_SSE2))
			k = QR_KERNEL_SSE2;
	} else if (!qr_kernel_available(k))
		return QR_ERR_UNSUPPORTED;
#ifdef QR_HAVE_X86_KERNELS
	if (k == QR_KERNEL_SSE2)
		ops = &qr_kernel_sse2;
	else if (k == QR_KERNEL_AVX2)
		ops = &qr_kernel_avx2;
	else if (k == QR_KERNEL_AVX512)
		ops = &qr_kernel_avx512;
#endif
	active_kernel = k;
	active_ops = ops;
	return QR_OK;
}

enum qr_kernel
qr_kernel_active(void)
{
	if (active_kernel == QR_KERNEL_AUTO)
		(void)qr_kernel_select(QR_KERNEL_AUTO);
	return active_kernel;
}

/*
 * Any layout the packed routines do not take: blocks are copied into a
 * packed host-order buffer, rotated there by the packed routine (and the
 * scalar reference for its tail) and copied back, so only the three
 * components of each vector are touched.
 */
static void
rotate_blocked(const struct qr_kernel_ops *ops, const struct qr_affine *a,
    enum qr_scalar scalar, unsigned char *p, size_t count, size_t stride)
{
	_Alignas(64) unsigned char buf[QR_BLOCK * 3 * sizeof(double)];
	int f32 = scalar == QR_F32 || scalar == QR_F32_SWAPPED;
	enum qr_scalar host = f32 ? QR_F32 : QR_F64;
	size_t n, done, size = f32 ? 3 * sizeof(float) : 3 * sizeof(double);

	for (;;) {
		n = count < QR_BLOCK ? count : QR_BLOCK;
		qr_pack(scalar, p, n, stride, buf);
		done = f32 ? ops->packed_f32(a, buf, n) :
		    ops->packed_f64(a, buf, n);
		if (done < n)
			qr_affine_scalar(a, host, buf + done * size, n - done,
			    size);
		qr_unpack(scalar, p, n, stride, buf);
		if ((count -= n) == 0)
			break;
		p += n * stride;
	}
}

/* Below this many vectors the scalar loop beats any SIMD set-up. */
#define QR_SHORT_RUN	16

void
qr_rotate(const struct qr_rotation *rot, enum qr_vector_kind kind,
    enum qr_scalar scalar, void *data, size_t count, size_t stride)
{
	const struct qr_kernel_ops *ops;
	struct qr_affine a;
	unsigned char *p = data;
	size_t done = 0;

	if (count == 0 || rot->is_identity)
		return;
	if (active_kernel == QR_KERNEL_AUTO)
		(void)qr_kernel_select(QR_KERNEL_AUTO);
	if (rot->is_permutation) {
		qr_permute_scalar(rot, kind, scalar, data, count, stride);
		return;
	}
	memcpy(a.m, rot->r.m, sizeof(a.m));
	if (kind == QR_POINTS)
		memcpy(a.t, rot->t, sizeof(a.t));
	else
		a.t[0] = a.t[1] = a.t[2] = 0;

	/* Fewer vectors than any SIMD block (text formats rotate one). */
	if ((ops = active_ops) == NULL || count < QR_SHORT_RUN) {
		qr_affine_scalar(&a, scalar, p, count, stride);
		return;
	}
	if (scalar == QR_F32 && stride == 3 * sizeof(float))
		done = ops->packed_f32(&a, p, count);
	else if (scalar == QR_F32 && ops->strided_f32 != NULL)
		done = ops->strided_f32(&a, p, count, stride);
	else if (scalar == QR_F64 && stride == 3 * sizeof(double))
		done = ops->packed_f64(&a, p, count);
	else {
		rotate_blocked(ops, &a, scalar, p, count, stride);
		return;
	}
	if (done < count)
		qr_affine_scalar(&a, scalar, p + done * stride, count - done,
		    stride);
}
