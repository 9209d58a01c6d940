"""Page layout shared by the report's pages and the design studies: the A4 page, the
smallest type, a page of text, wrapping to the page width, constrained-layout axes."""

from __future__ import annotations

__all__ = ["A4", "MIN_FONTSIZE", "text_page", "text_pages"]


#: Page size of every page [in]: A4 portrait.
A4 = (8.27, 11.69)

#: Smallest type on a page [pt] (at print size, A4).
MIN_FONTSIZE = 7.0


def text_page(title: str, lines, *, fontsize: float = 8.0):
    """An A4 page of monospaced text (tables), as a matplotlib figure."""
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=A4)
    fig.text(0.06, 0.96, title, fontsize=14, weight="bold", va="top")
    fig.text(0.06, 0.92, "\n".join(lines), fontsize=fontsize, family="monospace", va="top")
    return fig


def _wrap(text: str, fontsize: float, *, width_in: float = A4[0] - 0.9) -> str:
    """`text` with each of its lines wrapped to fit `width_in` [in] of a page at
    `fontsize` [pt] (proportional type, about 0.55 em a character)."""
    import textwrap

    chars = max(20, int(width_in * 72.0 / (0.55 * fontsize)))
    return "\n".join(textwrap.fill(line, chars) if line else "" for line in text.split("\n"))


def _page(nrows: int = 1, ncols: int = 1, **kwargs):
    """An A4 portrait page of axes laid out by matplotlib's constrained layout (titles,
    labels and legends kept inside the page)."""
    import matplotlib.pyplot as plt

    return plt.subplots(nrows, ncols, figsize=A4, layout="constrained", **kwargs)


def _frequency_axis(ax):
    """Minor ticks of a logarithmic frequency axis at 2 and 5 of each decade (fewer ticks
    for the layout to measure than matplotlib's 2 to 9)."""
    from matplotlib.ticker import LogLocator

    ax.xaxis.set_minor_locator(LogLocator(subs=(2.0, 5.0)))


def _suptitle(fig, text: str, fontsize: float = 11.0):
    """The page title, wrapped to the page width."""
    return fig.suptitle(_wrap(text, fontsize), fontsize=fontsize)


def text_pages(title: str, lines, *, per_page: int = 88, fontsize: float = 7.0) -> list:
    """`lines` on as many `text_page` pages as they need, `per_page` lines a page at
    most, each page broken at the last blank line before its limit where there is one
    (a table kept whole); the pages after the first titled "… (k of n)". The type is
    `fontsize` [pt], or smaller where the longest line would not fit the page's width
    (monospaced, 0.6 em a character)."""
    lines = list(lines)
    longest = max((len(line) for line in lines), default=1)
    fontsize = min(fontsize, (A4[0] - 0.9) * 72.0 / (0.61 * longest))
    chunks = []
    while lines:
        cut = len(lines) if len(lines) <= per_page else per_page
        if cut < len(lines):
            blank = max((i for i in range(cut) if not lines[i].strip()), default=0)
            cut = blank + 1 if blank > per_page // 2 else cut
        chunks.append(lines[:cut])
        lines = lines[cut:]
    n = len(chunks)
    return [text_page(title if n == 1 else f"{title} ({k + 1} of {n})", chunk, fontsize=fontsize)
            for k, chunk in enumerate(chunks)]
