"""One module of checks per rubric part."""

from . import comparison, fieldlog, fm, numerical, simplified, web

#: part key -> module with check(ctx, base)
PARTS = {"simplified": simplified, "numerical": numerical, "fieldlog": fieldlog, "fm": fm,
         "web": web, "comparison": comparison}
