/*
 * The preview's bitmap font (font.c): lowercase letters, digits, X Y Z
 * and the punctuation of numbers and titles; any other character but a
 * space draws as '?'.
 */
#ifndef QUATROT_FONT_H
#define QUATROT_FONT_H

/* A glyph's size in pixels; text advances one column more per glyph. */
#define QR_GLYPH_W	5
#define QR_GLYPH_H	8

/*
 * Whether pixel (x, y) of c's glyph is ink: x from 0 (left) to
 * QR_GLYPH_W - 1, y from 0 (top) to QR_GLYPH_H - 1; 0 outside it.
 */
int	qr_font_ink(char c, int x, int y);

#endif /* !QUATROT_FONT_H */
