"""The one XML parser every part of a file is read with.

expat, with document type declarations, entity declarations and external entities refused
(OOXML has none), which rules out entity expansion ("billion laughs") and reading other files
through an entity, as defusedxml does; a refused part raises :class:`XmlRefused`.
"""

from __future__ import annotations

from xml.parsers import expat

from ..errors import XmlRefused

#: What a malformed part raises.
ExpatError = expat.ExpatError


def _refuse(*args):
    raise XmlRefused()


def parser(start=None, end=None, text=None, namespaces: bool = False):
    """A hardened expat parser with these handlers (element start, element end, text; text
    buffered into one call per run). ``namespaces``: tags come as "URI local"."""
    p = expat.ParserCreate(namespace_separator=" ") if namespaces else expat.ParserCreate()
    p.StartDoctypeDeclHandler = _refuse
    p.EntityDeclHandler = _refuse
    p.UnparsedEntityDeclHandler = _refuse
    p.ExternalEntityRefHandler = _refuse
    p.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    p.buffer_text = True
    if start:
        p.StartElementHandler = start
    if end:
        p.EndElementHandler = end
    if text:
        p.CharacterDataHandler = text
    return p


def parse(data: bytes, start=None, end=None, text=None, namespaces: bool = False) -> None:
    """Parse one part (bytes) with :func:`parser`."""
    parser(start, end, text, namespaces).Parse(data, True)


def parse_file(f, start=None, end=None, text=None, namespaces: bool = False) -> None:
    """Parse one part read from a file object (a zip member) with :func:`parser`."""
    parser(start, end, text, namespaces).ParseFile(f)
