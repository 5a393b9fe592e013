"""A log-log line plot rasterised with numpy (no plotting dependency):
axes with decade ticks, 5x7 bitmap labels, one polyline with markers per
series and a legend. Returns an RGBA float array (linear) for
furrow._core.write_image."""
import math

import numpy as np

_FONT = {  # 5x7 glyphs, rows top to bottom
    "0": ["01110", "10001", "10011", "10101", "11001", "10001", "01110"],
    "1": ["00100", "01100", "00100", "00100", "00100", "00100", "01110"],
    "2": ["01110", "10001", "00001", "00010", "00100", "01000", "11111"],
    "3": ["11110", "00001", "00001", "01110", "00001", "00001", "11110"],
    "4": ["00010", "00110", "01010", "10010", "11111", "00010", "00010"],
    "5": ["11111", "10000", "11110", "00001", "00001", "10001", "01110"],
    "6": ["00110", "01000", "10000", "11110", "10001", "10001", "01110"],
    "7": ["11111", "00001", "00010", "00100", "01000", "01000", "01000"],
    "8": ["01110", "10001", "10001", "01110", "10001", "10001", "01110"],
    "9": ["01110", "10001", "10001", "01111", "00001", "00010", "01100"],
    ".": ["00000", "00000", "00000", "00000", "00000", "01100", "01100"],
    ",": ["00000", "00000", "00000", "00000", "01100", "00100", "01000"],
    "-": ["00000", "00000", "00000", "11111", "00000", "00000", "00000"],
    "+": ["00000", "00100", "00100", "11111", "00100", "00100", "00000"],
    "=": ["00000", "00000", "11111", "00000", "11111", "00000", "00000"],
    "%": ["11000", "11001", "00010", "00100", "01000", "10011", "00011"],
    "(": ["00010", "00100", "01000", "01000", "01000", "00100", "00010"],
    ")": ["01000", "00100", "00010", "00010", "00010", "00100", "01000"],
    "/": ["00000", "00001", "00010", "00100", "01000", "10000", "00000"],
    ":": ["00000", "01100", "01100", "00000", "01100", "01100", "00000"],
    " ": ["00000"] * 7,
    "a": ["00000", "00000", "01110", "00001", "01111", "10001", "01111"],
    "b": ["10000", "10000", "10110", "11001", "10001", "10001", "11110"],
    "c": ["00000", "00000", "01110", "10000", "10000", "10001", "01110"],
    "d": ["00001", "00001", "01101", "10011", "10001", "10001", "01111"],
    "e": ["00000", "00000", "01110", "10001", "11111", "10000", "01110"],
    "f": ["00110", "01001", "01000", "11100", "01000", "01000", "01000"],
    "g": ["00000", "01111", "10001", "10011", "01101", "00001", "01110"],
    "h": ["10000", "10000", "10110", "11001", "10001", "10001", "10001"],
    "i": ["00100", "00000", "01100", "00100", "00100", "00100", "01110"],
    "j": ["00010", "00000", "00110", "00010", "00010", "10010", "01100"],
    "k": ["10000", "10000", "10010", "10100", "11000", "10100", "10010"],
    "l": ["01100", "00100", "00100", "00100", "00100", "00100", "01110"],
    "m": ["00000", "00000", "11010", "10101", "10101", "10001", "10001"],
    "n": ["00000", "00000", "10110", "11001", "10001", "10001", "10001"],
    "o": ["00000", "00000", "01110", "10001", "10001", "10001", "01110"],
    "p": ["00000", "00000", "11110", "10001", "11110", "10000", "10000"],
    "q": ["00000", "00000", "01101", "10011", "01111", "00001", "00001"],
    "r": ["00000", "00000", "10110", "11001", "10000", "10000", "10000"],
    "s": ["00000", "00000", "01110", "10000", "01110", "00001", "11110"],
    "t": ["01000", "01000", "11100", "01000", "01000", "01001", "00110"],
    "u": ["00000", "00000", "10001", "10001", "10001", "10011", "01101"],
    "v": ["00000", "00000", "10001", "10001", "10001", "01010", "00100"],
    "w": ["00000", "00000", "10001", "10001", "10101", "10101", "01010"],
    "x": ["00000", "00000", "10001", "01010", "00100", "01010", "10001"],
    "y": ["00000", "00000", "10001", "10001", "01111", "00001", "01110"],
    "z": ["00000", "00000", "11111", "00010", "00100", "01000", "11111"],
    "E": ["11111", "10000", "10000", "11110", "10000", "10000", "11111"],
    "M": ["10001", "11011", "10101", "10101", "10001", "10001", "10001"],
    "R": ["11110", "10001", "10001", "11110", "10100", "10010", "10001"],
    "S": ["01111", "10000", "10000", "01110", "00001", "00001", "11110"],
}

# Linear RGB (the PNG writer applies the sRGB curve).
COLORS = [(0.0, 0.13, 0.6), (0.7, 0.05, 0.02), (0.0, 0.35, 0.05), (0.6, 0.25, 0.0),
          (0.35, 0.0, 0.45), (0.0, 0.3, 0.35), (0.3, 0.3, 0.3), (0.8, 0.0, 0.35),
          (0.35, 0.35, 0.0), (0.0, 0.0, 0.0)]
MARKERS = ["circle", "square", "triangle", "diamond", "circle", "square", "triangle",
           "diamond", "square", "circle"]


class Canvas:
    def __init__(self, width, height):
        self.rgba = np.ones((height, width, 4), np.float32)
        self.h, self.w = height, width
        yy, xx = np.mgrid[0:height, 0:width]
        self._yy, self._xx = yy, xx

    def dot(self, x, y, r, color):
        x0, x1 = max(0, int(x - r - 1)), min(self.w, int(x + r + 2))
        y0, y1 = max(0, int(y - r - 1)), min(self.h, int(y + r + 2))
        if x0 >= x1 or y0 >= y1:
            return
        d = np.hypot(self._xx[y0:y1, x0:x1] + 0.5 - x, self._yy[y0:y1, x0:x1] + 0.5 - y)
        a = np.clip(r + 0.5 - d, 0, 1)[..., None]
        px = self.rgba[y0:y1, x0:x1, :3]
        px[:] = px * (1 - a) + np.asarray(color, np.float32) * a

    def line(self, x0, y0, x1, y1, width, color):
        n = int(max(abs(x1 - x0), abs(y1 - y0)) * 2) + 1
        for t in np.linspace(0, 1, n):
            self.dot(x0 + t * (x1 - x0), y0 + t * (y1 - y0), width / 2, color)

    def rect(self, x0, y0, x1, y1, color):
        self.rgba[max(0, int(y0)):max(0, int(y1)), max(0, int(x0)):max(0, int(x1)), :3] = color

    def marker(self, kind, x, y, size, color):
        if kind == "circle":
            self.dot(x, y, size, color)
        elif kind == "square":
            self.rect(x - size, y - size, x + size + 1, y + size + 1, color)
        elif kind == "triangle":
            for k in range(int(2 * size) + 1):
                half = k / 2
                self.rect(x - half, y - size + k, x + half + 1, y - size + k + 1, color)
        else:  # diamond
            for k in range(-int(size), int(size) + 1):
                half = size - abs(k)
                self.rect(x - half, y + k, x + half + 1, y + k + 1, color)

    def text(self, x, y, s, color=(0, 0, 0), scale=1, anchor="left"):
        """Draw s with its top at y; anchor left / right / centre at x."""
        width = len(s) * 6 * scale
        if anchor == "right":
            x -= width
        elif anchor == "centre":
            x -= width // 2
        for i, ch in enumerate(s):
            glyph = _FONT.get(ch, _FONT.get(ch.lower(), _FONT[" "]))
            for r, row in enumerate(glyph):
                for c, bit in enumerate(row):
                    if bit == "1":
                        px = x + (6 * i + c) * scale
                        py = y + r * scale
                        self.rect(px, py, px + scale, py + scale, color)

    def text_vertical(self, x, y, s, color=(0, 0, 0), scale=1):
        """Text rotated 90 degrees counter-clockwise, centred vertically at y."""
        length = len(s) * 6 * scale
        y0 = y + length // 2
        for i, ch in enumerate(s):
            glyph = _FONT.get(ch, _FONT.get(ch.lower(), _FONT[" "]))
            for r, row in enumerate(glyph):
                for c, bit in enumerate(row):
                    if bit == "1":
                        px = x + r * scale
                        py = y0 - (6 * i + c) * scale
                        self.rect(px, py - scale, px + scale, py, color)


def _tick_label(v):
    if v >= 1:
        return f"{v:g}"
    return f"{v:.10f}".rstrip("0")


def loglog_plot(series, xlabel, ylabel, title="", width=1100, height=650):
    """series: [(label, [(x, y), ...])] with x, y > 0. Returns RGBA (H, W, 4)."""
    cv = Canvas(width, height)
    left, right, top, bottom = 120, width - 330, 50, height - 80
    xs = [x for _, pts in series for x, _ in pts if x > 0]
    ys = [y for _, pts in series for _, y in pts if y > 0]
    if not xs or not ys:
        return cv.rgba
    lx0, lx1 = math.floor(math.log10(min(xs))), math.ceil(math.log10(max(xs)))
    ly0, ly1 = math.floor(math.log10(min(ys))), math.ceil(math.log10(max(ys)))
    lx1, ly1 = max(lx1, lx0 + 1), max(ly1, ly0 + 1)

    def px(x):
        return left + (math.log10(x) - lx0) / (lx1 - lx0) * (right - left)

    def py(y):
        return bottom - (math.log10(y) - ly0) / (ly1 - ly0) * (bottom - top)

    grid, ink = (0.8, 0.8, 0.8), (0.0, 0.0, 0.0)
    for e in range(lx0, lx1 + 1):
        for m in (1, 2, 5):
            v = m * 10.0 ** e
            if lx0 <= math.log10(v) <= lx1:
                x = px(v)
                cv.rect(x, top, x + 1, bottom, grid if m == 1 else (0.93, 0.93, 0.93))
                if m == 1 or (lx1 - lx0) <= 2:
                    cv.text(int(x), bottom + 8, _tick_label(v), ink, 2, "centre")
    for e in range(ly0, ly1 + 1):
        for m in (1, 2, 5):
            v = m * 10.0 ** e
            if ly0 <= math.log10(v) <= ly1:
                y = py(v)
                cv.rect(left, y, right, y + 1, grid if m == 1 else (0.93, 0.93, 0.93))
                if m == 1 or (ly1 - ly0) <= 2:
                    cv.text(left - 8, int(y) - 7, _tick_label(v), ink, 2, "right")
    cv.rect(left, top, left + 2, bottom + 1, ink)
    cv.rect(left, bottom, right + 1, bottom + 2, ink)
    cv.text((left + right) // 2, bottom + 40, xlabel, ink, 2, "centre")
    cv.text_vertical(14, (top + bottom) // 2, ylabel, ink, 2)
    if title:
        cv.text((left + right) // 2, 10, title, ink, 2, "centre")
    for i, (label, pts) in enumerate(series):
        color, marker = COLORS[i % len(COLORS)], MARKERS[i % len(MARKERS)]
        pts = sorted(p for p in pts if p[0] > 0 and p[1] > 0)
        for (x0, y0), (x1, y1) in zip(pts[:-1], pts[1:]):
            cv.line(px(x0), py(y0), px(x1), py(y1), 2.0, color)
        for x, y in pts:
            cv.marker(marker, px(x), py(y), 4, color)
        ly = top + 10 + 30 * i
        cv.line(right + 16, ly + 7, right + 44, ly + 7, 2.0, color)
        cv.marker(marker, right + 30, ly + 7, 4, color)
        cv.text(right + 52, ly, label, ink, 2)
    return cv.rgba
