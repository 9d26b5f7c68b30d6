/* What the format modules share (the job's warnings and buffers, bounds); see format.h. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "format.h"

void
qr_job_free(struct qr_job *job)
{
	qr_buf_free(&job->libs);
}

void
qr_job_warn(struct qr_job *job, uint64_t line, const char *fmt, ...)
{
	char text[512];
	size_t used = strlen(job->warnings);
	int n = 0;
	va_list ap;

	if (line > 0)
		n = snprintf(text, sizeof(text), "line %llu: ",
		    (unsigned long long)line);
	va_start(ap, fmt);
	vsnprintf(text + n, sizeof(text) - (size_t)n, fmt, ap);
	va_end(ap);
	if (used + strlen(text) + 1 < sizeof(job->warnings))
		snprintf(job->warnings + used, sizeof(job->warnings) - used,
		    "%s\n", text);
	else
		job->warnings_dropped++;
}

void
qr_job_position(struct qr_job *job, const double p[3])
{
	qr_bounds_add(&job->bounds, p);
	if (job->geometry != NULL)
		qr_geometry_vertex(job->geometry, p);
}

void
qr_job_tap(struct qr_job *job, const void *record, enum qr_vector_kind kind,
    const enum qr_tap_type type[3], const double value[3], const float *f32,
    const void *const at[3], const size_t len[3])
{
	const struct qr_reader *in;
	struct qr_tapped v;
	int i;

	if (job->tap == NULL)
		return;
	in = job->tap->in;
	v.record = in->offset + (uint64_t)((const char *)record - in->buf);
	v.kind = kind;
	for (i = 0; i < 3; i++) {
		v.type[i] = type[i];
		v.value[i] = value[i];
		v.value_f32[i] = f32 != NULL ? f32[i] : (float)value[i];
		v.offset[i] = in->offset +
		    (uint64_t)((const char *)at[i] - in->buf);
		v.length[i] = (uint32_t)len[i];
	}
	job->tap->vector(job->tap->ctx, &v);
}

void
qr_bounds_init(struct qr_bounds *b)
{
	int i;

	for (i = 0; i < 3; i++) {
		b->min[i] = INFINITY;
		b->max[i] = -INFINITY;
		b->sum[i] = 0;
	}
	b->count = 0;
}

void
qr_bounds_add(struct qr_bounds *b, const double p[3])
{
	int i;

	for (i = 0; i < 3; i++) {
		if (p[i] < b->min[i])
			b->min[i] = p[i];
		if (p[i] > b->max[i])
			b->max[i] = p[i];
		b->sum[i] += p[i];
	}
	b->count++;
}

void
qr_bounds_merge(struct qr_bounds *b, const struct qr_bounds *o)
{
	int i;

	for (i = 0; i < 3; i++) {
		if (o->min[i] < b->min[i])
			b->min[i] = o->min[i];
		if (o->max[i] > b->max[i])
			b->max[i] = o->max[i];
		b->sum[i] += o->sum[i];
	}
	b->count += o->count;
}
