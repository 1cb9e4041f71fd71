"""
Where a URDF comes from: a file, or its text, read into an XML element tree.

:func:`read_urdf_xml` takes what :func:`~ik_core.model.urdf.load_urdf` is given:

* **A path** (``os.PathLike``, or a ``str`` that is not XML text): the file must be a regular
  file (a directory, a FIFO, ``/dev/zero`` or a socket is refused as "not a regular file"
  without reading it) of at most :data:`MAX_URDF_BYTES`, read as an XML document: its bytes
  decoded as its encoding declaration says.
* **Text** (a ``str`` that starts with ``<`` once a leading byte order mark and white space are
  stripped, see :func:`is_urdf_text`): parsed from its characters, whatever encoding its XML
  declaration names (the characters are already decoded: ``gelenk_ä`` stays ``gelenk_ä``).
* **Bytes**: an XML document, as a file's content is (its declaration and byte order mark
  decide its encoding).

Text and bytes are held to the same :data:`MAX_URDF_BYTES` as files (``ik_node`` refuses a
longer ``robot_description`` message with it too).  The XML parser resolves no external entity
and reads nothing from the network.

Every refusal is a :class:`~ik_core.errors.UrdfError` of one line naming the file (or
``<xml string>``); no message echoes more than a few dozen characters of the text.
"""

from __future__ import annotations

import os
import stat

from ..errors import UrdfError
from ..text import shorten

# the largest URDF read: the text of a large robot is about 1 MB (meshes are files it names, not
# its content); 16 MiB refuses a runaway file or publisher before the XML parser sees it
MAX_URDF_BYTES = 16 * 1024 * 1024
TEXT_LABEL = '<xml string>'
_LEADING = '\ufeff \t\r\n'  # a byte order mark and XML white space, stripped before text
_PATH_SHOWN = 160  # characters of a path kept in messages (its end, where the file's name is)
_FILE_KINDS = (
    (stat.S_ISDIR, 'a directory'),
    (stat.S_ISFIFO, 'a FIFO'),
    (stat.S_ISCHR, 'a character device'),
    (stat.S_ISBLK, 'a block device'),
    (stat.S_ISSOCK, 'a socket'),
)


def is_urdf_text(text: str) -> bool:
    """Whether the ``str`` ``text`` is XML text rather than a path: ``<`` after a BOM and space."""
    return text.lstrip(_LEADING).startswith('<')


def path_label(path) -> str:
    """Return a path as messages show it: printable, its last :data:`_PATH_SHOWN` characters."""
    text = os.fsdecode(path)
    if len(text) > _PATH_SHOWN:
        text = '…' + text[-_PATH_SHOWN:]
    return shorten(text, _PATH_SHOWN + 1)


def _kind(mode):
    return next((what for test, what in _FILE_KINDS if test(mode)), 'not a file')


def _too_large(label, size):
    return UrdfError(f'{label}: the URDF has {size} bytes, more than {MAX_URDF_BYTES}')


def _read_file(path) -> tuple[bytes, str]:
    """Return the bytes of the regular file ``path`` and its label."""
    label = path_label(path)
    where = f'URDF file {label!r}'
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise UrdfError(
            f'{where} does not exist (and the argument is not URDF XML text)'
        ) from None
    except (OSError, ValueError) as e:  # a NUL in the name, a name too long, permissions
        raise UrdfError(f'{where} cannot be read: {getattr(e, "strerror", None) or e}') from None
    if not stat.S_ISREG(st.st_mode):
        raise UrdfError(f'{where} is not a regular file: it is {_kind(st.st_mode)}')
    if st.st_size > MAX_URDF_BYTES:
        raise _too_large(label, st.st_size)
    try:
        # non-blocking: a file replaced by a FIFO since the stat is not waited on
        fd = os.open(path, os.O_RDONLY | getattr(os, 'O_NONBLOCK', 0))
    except OSError as e:
        raise UrdfError(f'{where} cannot be read: {e.strerror or e}') from None
    with os.fdopen(fd, 'rb') as f:
        mode = os.fstat(f.fileno()).st_mode
        if not stat.S_ISREG(mode):
            raise UrdfError(f'{where} is not a regular file: it is {_kind(mode)}')
        try:
            data = f.read(MAX_URDF_BYTES + 1)  # a file that grew since the stat is cut here
        except OSError as e:
            raise UrdfError(f'{where} cannot be read: {e.strerror or e}') from None
    if len(data) > MAX_URDF_BYTES:
        raise _too_large(label, f'over {MAX_URDF_BYTES}')
    return data, label


def _document_bytes(data: bytes) -> bytes:
    """Return ``data`` without white space before its first ``<`` (after a UTF-8 BOM)."""
    body = data[3:] if data.startswith(b'\xef\xbb\xbf') else data
    stripped = body.lstrip(b' \t\r\n')
    return stripped if stripped.startswith(b'<') else data


def urdf_source(path_or_xml) -> tuple[bytes, str, bool]:
    """
    Return ``(data, label, is_text)``: the URDF's bytes and its label for messages.

    ``is_text``: ``data`` is text encoded as UTF-8 here (its XML declaration is ignored).
    """
    if isinstance(path_or_xml, (bytes, bytearray, memoryview)):
        data = bytes(path_or_xml)
        if len(data) > MAX_URDF_BYTES:
            raise _too_large(TEXT_LABEL, len(data))
        return _document_bytes(data), TEXT_LABEL, False
    if isinstance(path_or_xml, str) and is_urdf_text(path_or_xml):
        try:
            data = path_or_xml.lstrip(_LEADING).encode('utf-8')
        except UnicodeEncodeError as e:  # a lone surrogate: not text
            raise UrdfError(f'{TEXT_LABEL}: the URDF text is not valid Unicode ({e.reason} '
                            f'at character {e.start})') from None
        if len(data) > MAX_URDF_BYTES:
            raise _too_large(TEXT_LABEL, len(data))
        return data, TEXT_LABEL, True
    if isinstance(path_or_xml, (str, os.PathLike)):
        data, label = _read_file(path_or_xml)
        return _document_bytes(data), label, False
    raise UrdfError(
        f'load_urdf takes a path or URDF XML text, got {type(path_or_xml).__name__}'
    )


def parse_xml(data: bytes, label: str, is_text: bool):
    """Return the ``<robot>`` element of ``data`` (lxml); :class:`UrdfError` if it is not one."""
    from lxml import etree

    parser = etree.XMLParser(
        encoding='utf-8' if is_text else None,
        resolve_entities=False,
        no_network=True,
        load_dtd=False,
        huge_tree=False,
        remove_comments=True,
        remove_pis=True,
    )
    try:
        root = etree.fromstring(data, parser=parser)
    except etree.XMLSyntaxError as e:
        raise UrdfError(f'{label}: URDF is not well-formed XML: {shorten(e, 200)}') from None
    if root is None or root.tag != 'robot':
        tag = '' if root is None else shorten(root.tag)
        raise UrdfError(f'{label}: URDF root element must be <robot>, got <{tag}>')
    return root


def read_urdf_xml(path_or_xml):
    """Return ``(root, label)``: the URDF's ``<robot>`` element and its label for messages."""
    data, label, is_text = urdf_source(path_or_xml)
    return parse_xml(data, label, is_text), label
