"""The key reference of a document, generated from its JSON Schema (issue 39, docs by task):
one table per object, each key with its type, default, allowed values and description, so the
reference says what the readers' tables say and nothing else.
  python3 scripts/schema_keys.py SCHEMA.json TITLE > docs/reference/KEYS.md
  python3 scripts/schema_keys.py SCHEMA.json TITLE --check docs/reference/KEYS.md
(--check exits 1, naming the file, where it differs from what the schema gives.)"""
import json
import sys


def kind(s):
    if "const" in s:
        return f"`{json.dumps(s['const'])}`"
    if "enum" in s:
        return "one of " + ", ".join(f"`{v}`" for v in s["enum"])
    t = s.get("type")
    if isinstance(t, list):
        t = " or ".join(t)
    if t == "array":
        item = s.get("items", {})
        n = s.get("minItems")
        size = f"{n} " if n is not None and n == s.get("maxItems") else ""
        return f"array of {size}{kind(item) if item else 'values'}"
    if "oneOf" in s or "anyOf" in s:
        return " or ".join(kind(x) for x in s.get("oneOf", s.get("anyOf")))
    return t or "value"


def bounds(s):
    parts = []
    for key, sign in (("minimum", ">="), ("exclusiveMinimum", ">"), ("maximum", "<="),
                      ("exclusiveMaximum", "<")):
        if key in s:
            parts.append(f"{sign} {s[key]:g}" if isinstance(s[key], (int, float)) else "")
    if "pattern" in s:
        parts.append(f"matches `{s['pattern']}`")
    return ", ".join(p for p in parts if p)


def cell(text):
    return str(text).replace("|", "\\|").replace("\n", " ")


def tables(schema, path, out):
    props = schema.get("properties")
    if not props:
        return
    required = set(schema.get("required", []))
    out.append(f"\n## `{path}`\n" if path else "\n## The document\n")
    if schema.get("description"):
        out.append(cell(schema["description"]) + "\n")
    out.append("| key | type | default | allowed | description |")
    out.append("|---|---|---|---|---|")
    nested = []
    for key in sorted(props):
        s = props[key]
        default = ("required" if key in required
                   else f"`{json.dumps(s['default'])}`" if "default" in s else "")
        out.append(f"| `{key}` | {cell(kind(s))} | {cell(default)} | {cell(bounds(s))} | "
                   f"{cell(s.get('description', ''))} |")
        inner = s.get("items", s) if s.get("type") == "array" else s
        if inner.get("properties"):
            name = (f"{path}.{key}" if path else key) + ("[]" if inner is not s else "")
            nested.append((name, inner))
    for p, s in nested:
        tables(s, p, out)


def render(schema_path, title):
    schema = json.load(open(schema_path))
    out = [f"# {title}", "",
           f"Generated from `{schema_path.split('/')[-2]}/{schema_path.split('/')[-1]}` by "
           "`bash scripts/write-schemas.sh` (which writes the schema from the readers' own tables"
           " first); a test keeps this page equal to it. Do not edit by hand."]
    tables(schema, "", out)
    return "\n".join(out) + "\n"


def main():
    text = render(sys.argv[1], sys.argv[2])
    if len(sys.argv) > 4 and sys.argv[3] == "--check":
        if open(sys.argv[4]).read() != text:
            print(f"{sys.argv[4]} differs from {sys.argv[1]}: run bash scripts/write-schemas.sh")
            sys.exit(1)
        return
    sys.stdout.write(text)


if __name__ == "__main__":
    main()
