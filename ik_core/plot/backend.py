"""matplotlib with the Agg backend, imported on first use only."""

from __future__ import annotations


def pyplot():
    """
    ``matplotlib.pyplot`` on the Agg backend (renders to files; needs no display).

    Raises ``ImportError`` with the install hint when matplotlib is missing.
    """
    try:
        import matplotlib
    except ImportError as e:
        raise ImportError(
            "the pictures need matplotlib: pip install 'ik_node[plot]' (make installs it)"
        ) from e
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    return plt


def save_png(fig, path, dpi=100):
    """
    Write ``fig`` to the PNG file ``path`` with a 256-colour palette.

    Line drawings lose nothing visible and the files shrink about threefold
    (pictures committed under ``docs/`` stay small).  Pillow comes with
    matplotlib.
    """
    import io

    from PIL import Image

    buf = io.BytesIO()
    fig.savefig(buf, format='png', dpi=dpi)
    buf.seek(0)
    with Image.open(buf) as im:
        im.convert('RGB').quantize(colors=256, method=Image.Quantize.MEDIANCUT).save(
            path, format='PNG', optimize=True
        )
