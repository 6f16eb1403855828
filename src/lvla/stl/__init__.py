"""Signal Temporal Logic: syntax tree, rtamt-syntax parser/printer, robust semantics, templates."""
