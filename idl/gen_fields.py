#!/usr/bin/env python3
"""gen_fields.py: the field table of every IDL struct, generated from idl/*.idl at build time.

Reads the project's IDL (the small subset it uses: modules, consts, enums, structs of
primitive types, bounded or unbounded strings, enums, nested structs and fixed arrays;
#include, #ifndef/#define/#endif guards, // and /* */ comments) and writes

  OUT/fcs/msg/field_table.hpp  per struct, its flattened fields (name, IDL type, unit, kind,
                               member, array size) as constexpr tables; no Fast DDS needed
  OUT/fcs/msg/fields.hpp       visitFields(msg, v): v(field, value) for every scalar element
                               of a fastddsgen-generated message, const and mutable; the
                               struct <-> table traits; enumerator names

Anything it does not understand fails the build with FILE:LINE and what it met: it never
skips a field. The rules (docs/recording.md, "Field names"):

  names  one name per scalar element: a nested struct's members are joined with '.'
         (header.step), array elements indexed with [i] (x[6], a[1][2] for two dimensions).
  units  from the member's comment (its trailing // comment and the comment lines right
         under it, indented past the member):
         - an array whose comment has a bracketed element list with unit groups, e.g.
           "[pn pe pd (m, NED), u v w (m/s)]": each group gives the unit of the elements
           named since the previous group; the names must number the array's elements;
         - else the first parenthesised group whose first word is a unit: "(rad)",
           "(m, up)", "(ns since the epoch)";
         - else the unit the member's name ends with: _s, _ns, _rad, _radps, _mps, _m, _N;
         - else none. A comment unit and a name suffix that disagree are an error, and so is
           a group that lists several units, e.g. "(rad, m)".
         A unit is one of the symbols below, joined by '/' or '*', each with an optional ^N.

Usage: gen_fields.py --out-dir DIR [-I DIR] IDL...   (write the headers)
       gen_fields.py --list [-I DIR] IDL...          (print "Struct name type unit" lines)
       gen_fields.py --json [-I DIR] IDL...          (print the tables as JSON)
"""
import argparse
import json
import os
import re
import sys

UNIT_SYMBOLS = {"s", "ms", "us", "ns", "min", "h", "m", "km", "mm", "rad", "deg", "N", "Nm", "kg", "g", "Hz",
                "Pa", "kPa", "W", "J", "A", "K", "B"}
NAME_SUFFIX_UNITS = {"_ns": "ns", "_s": "s", "_rad": "rad", "_radps": "rad/s", "_mps": "m/s", "_m": "m", "_N": "N"}
UNIT_RE = re.compile(r"^([A-Za-z]+)(\^-?\d+)?([*/]([A-Za-z]+)(\^-?\d+)?)*$")

# IDL primitive type -> (kind, the spelling kept in the table)
PRIMITIVES = {
    ("boolean",): ("kBool", "boolean"),
    ("octet",): ("kUint", "octet"),
    ("char",): ("kInt", "char"),
    ("short",): ("kInt", "short"),
    ("unsigned", "short"): ("kUint", "unsigned short"),
    ("long",): ("kInt", "long"),
    ("unsigned", "long"): ("kUint", "unsigned long"),
    ("long", "long"): ("kInt", "long long"),
    ("unsigned", "long", "long"): ("kUint", "unsigned long long"),
    ("float",): ("kReal", "float"),
    ("double",): ("kReal", "double"),
    **{(f"int{n}",): ("kInt", f"int{n}") for n in (8, 16, 32, 64)},
    **{(f"uint{n}",): ("kUint", f"uint{n}") for n in (8, 16, 32, 64)},
}
UNSUPPORTED = {"sequence", "map", "wstring", "wchar", "any", "fixed", "union", "typedef", "interface", "bitset",
               "bitmask", "valuetype", "exception", "native", "struct_forward"}


class IdlError(Exception):
    def __init__(self, where, message):
        super().__init__(f"{where[0]}:{where[1]}: {message}")


# ---- lexing ----------------------------------------------------------------------------------

TOKEN_RE = re.compile(r"\s*(?:(::|[A-Za-z_][A-Za-z0-9_]*|0[xX][0-9a-fA-F]+|\d+(?:\.\d*)?(?:[eE][-+]?\d+)?|"
                      r"\"(?:[^\"\\]|\\.)*\"|'(?:[^'\\]|\\.)*'|[{}\[\]<>;,=:()@+\-*/%~|&^]))")


class Token:
    def __init__(self, text, file, line, col):
        self.text, self.file, self.line, self.col = text, file, line, col

    @property
    def where(self):
        return (self.file, self.line)


class Source:
    """One IDL file as tokens, with its comments by line: {line: (column, text, comment_only)}."""

    def __init__(self, path, include_dirs):
        self.path = path
        self.tokens = []
        self.comments = {}
        self.includes = []
        try:
            with open(path, encoding="utf-8") as f:
                lines = f.read().split("\n")
        except OSError as e:
            raise IdlError((path, 0), f"cannot read: {e.strerror}") from None
        in_block = None  # (start line, column, text so far) of an open /* comment
        guards = []
        for n, raw in enumerate(lines, 1):
            line = raw.rstrip("\r")
            code, comment, comment_col = "", None, None
            i = 0
            if in_block is not None:
                end = line.find("*/")
                if end < 0:
                    in_block = (in_block[0], in_block[1], in_block[2] + " " + line.strip())
                    continue
                text = (in_block[2] + " " + line[:end].strip()).strip()
                self._add_comment(in_block[0], in_block[1], text, True)
                in_block = None
                i = end + 2
            while i < len(line):
                if line.startswith("//", i):
                    comment, comment_col = line[i + 2:].strip(), i
                    break
                if line.startswith("/*", i):
                    end = line.find("*/", i + 2)
                    if end < 0:
                        in_block = (n, i, line[i + 2:].strip())
                        break
                    self._add_comment(n, i, line[i + 2:end].strip(), not (code + line[end + 2:]).strip())
                    code += " " * (end + 2 - i)
                    i = end + 2
                    continue
                if line[i] == '"':  # a string literal: no comment inside it
                    end = line.find('"', i + 1)
                    end = len(line) - 1 if end < 0 else end
                    code += line[i:end + 1]
                    i = end + 1
                    continue
                code += line[i]
                i += 1
            if comment is not None:
                self._add_comment(n, comment_col, comment, not code.strip())
            stripped = code.strip()
            if stripped.startswith("#"):
                self._directive(stripped, n, include_dirs, guards)
                continue
            self._lex(code, n)
        if in_block is not None:
            raise IdlError((path, in_block[0]), "unterminated /* comment")
        if guards:
            raise IdlError((path, guards[-1]), "#ifndef without #endif")

    def _add_comment(self, line, col, text, only):
        if line in self.comments:  # two comments on a line: one text
            c = self.comments[line]
            self.comments[line] = (c[0], c[1] + " " + text, c[2] and only)
        else:
            self.comments[line] = (col, text, only)

    def _directive(self, text, n, include_dirs, guards):
        m = re.match(r'#\s*include\s*"([^"]+)"\s*$', text)
        if m:
            here = os.path.dirname(self.path)
            for d in [here, *include_dirs]:
                candidate = os.path.join(d, m.group(1))
                if os.path.isfile(candidate):
                    self.includes.append(os.path.normpath(candidate))
                    return
            raise IdlError((self.path, n), f'#include "{m.group(1)}": not found (searched {", ".join([here, *include_dirs])})')
        if re.match(r"#\s*ifndef\s+\w+\s*$", text):
            guards.append(n)
            return
        if re.match(r"#\s*define\s+\w+\s*$", text):
            return  # the include guard's define
        if re.match(r"#\s*endif\b", text):
            if not guards:
                raise IdlError((self.path, n), "#endif without #ifndef")
            guards.pop()
            return
        raise IdlError((self.path, n), f"preprocessor directive not understood: '{text}' (gen_fields.py knows "
                                       "#include \"FILE\" and #ifndef/#define/#endif include guards)")

    def _lex(self, code, n):
        pos = 0
        while pos < len(code):
            if not code[pos:].strip():
                break
            m = TOKEN_RE.match(code, pos)
            if not m:
                raise IdlError((self.path, n), f"unexpected character '{code[pos:].strip()[0]}'")
            self.tokens.append(Token(m.group(1), self.path, n, m.start(1)))
            pos = m.end()

    def member_comment(self, first, last):
        """The comment of a member declared from token `first` to its ';' `last`: the trailing
        comment on the line of the ';' (after it) and the comment-only lines right under it that
        are indented past the member's first column (a leading comment of the next one is not)."""
        c = self.comments.get(last.line)
        if c is None or c[0] < last.col or c[2]:
            return ""
        parts = [c[1]]
        n = last.line + 1
        while n in self.comments and self.comments[n][2] and self.comments[n][0] > first.col:
            parts.append(self.comments[n][1])
            n += 1
        return " ".join(parts)


# ---- parsing ---------------------------------------------------------------------------------

class Enum:
    def __init__(self, scoped, enumerators, where):
        self.scoped, self.enumerators, self.where = scoped, enumerators, where


class Member:
    def __init__(self, type_, name, dims, comment, where):
        self.type, self.name, self.dims, self.comment, self.where = type_, name, dims, comment, where


class Struct:
    def __init__(self, scoped, file, where):
        self.scoped, self.file, self.where, self.members = scoped, file, where, []


class Model:
    def __init__(self):
        self.structs, self.enums, self.consts = {}, {}, {}  # scoped name -> ...
        self.order = []  # structs in declaration order (includes first)
        self.files = []

    def declare(self, scoped, what, where):
        if scoped in self.structs or scoped in self.enums or scoped in self.consts:
            raise IdlError(where, f"'{scoped}' is declared twice")
        if isinstance(what, Struct):
            self.structs[scoped] = what
            self.order.append(what)
        elif isinstance(what, Enum):
            self.enums[scoped] = what
        else:
            self.consts[scoped] = what


class Parser:
    def __init__(self, source, model):
        self.src, self.model, self.toks, self.i, self.scope = source, model, source.tokens, 0, []

    def peek(self, k=0):
        return self.toks[self.i + k] if self.i + k < len(self.toks) else None

    def where(self):
        t = self.peek()
        if t is not None:
            return t.where
        last = self.toks[-1] if self.toks else None
        return (self.src.path, last.line if last else 1)

    def next(self, what="more"):
        t = self.peek()
        if t is None:
            raise IdlError(self.where(), f"unexpected end of file: expected {what}")
        self.i += 1
        return t

    def expect(self, text):
        t = self.next(f"'{text}'")
        if t.text != text:
            raise IdlError(t.where, f"expected '{text}', found '{t.text}'")
        return t

    def ident(self, what):
        t = self.next(what)
        if not re.match(r"^[A-Za-z_]\w*$", t.text):
            raise IdlError(t.where, f"expected {what}, found '{t.text}'")
        return t

    def parse(self):
        while self.peek() is not None:
            self.definition()

    def definition(self):
        t = self.peek()
        if t.text == "module":
            self.next()
            name = self.ident("a module name").text
            self.expect("{")
            self.scope.append(name)
            while self.peek() is not None and self.peek().text != "}":
                self.definition()
            self.expect("}")
            self.expect(";")
            self.scope.pop()
        elif t.text == "struct":
            self.struct()
        elif t.text == "enum":
            self.enum()
        elif t.text == "const":
            self.const()
        elif t.text == "@":
            raise IdlError(t.where, "annotations (@...) are not understood by gen_fields.py")
        elif t.text in UNSUPPORTED:
            raise IdlError(t.where, f"'{t.text}' is not understood by gen_fields.py (the IDL subset it reads: "
                                    "modules, consts, enums, structs of primitives, strings, enums, structs and fixed arrays)")
        else:
            raise IdlError(t.where, f"unexpected '{t.text}': expected module, struct, enum or const")

    def scoped(self, name):
        return "::".join([*self.scope, name])

    def const(self):
        start = self.next()
        while self.peek() is not None and self.peek().text != "=":
            self.next()
        name_tok = self.toks[self.i - 1]
        self.expect("=")
        while self.next("';'").text != ";":
            pass
        self.model.declare(self.scoped(name_tok.text), "const", start.where)

    def enum(self):
        start = self.next()
        name = self.ident("an enum name").text
        self.expect("{")
        enumerators = []
        while True:
            t = self.peek()
            if t is not None and t.text == "@":
                raise IdlError(t.where, "annotations (@value ...) are not understood by gen_fields.py")
            enumerators.append(self.ident("an enumerator").text)
            sep = self.next("',' or '}'")
            if sep.text == "}":
                break
            if sep.text != ",":
                raise IdlError(sep.where, f"expected ',' or '}}' after enumerator '{enumerators[-1]}', found '{sep.text}'")
        self.expect(";")
        self.model.declare(self.scoped(name), Enum(self.scoped(name), enumerators, start.where), start.where)

    def struct(self):
        start = self.next()
        name = self.ident("a struct name").text
        t = self.next("'{'")
        if t.text == ":":
            raise IdlError(t.where, "struct inheritance is not understood by gen_fields.py")
        if t.text == ";":
            raise IdlError(t.where, "forward declarations are not understood by gen_fields.py")
        if t.text != "{":
            raise IdlError(t.where, f"expected '{{' after struct {name}, found '{t.text}'")
        s = Struct(self.scoped(name), self.src.path, start.where)
        names = set()
        while self.peek() is not None and self.peek().text != "}":
            m = self.member()
            if m.name in names:
                raise IdlError(m.where, f"member '{m.name}' declared twice in {s.scoped}")
            names.add(m.name)
            s.members.append(m)
        self.expect("}")
        self.expect(";")
        if not s.members:
            raise IdlError(start.where, f"struct {s.scoped} has no members")
        self.model.declare(s.scoped, s, start.where)

    def member(self):
        first = self.peek()
        if first.text == "@":
            raise IdlError(first.where, "annotations (@key, @optional, ...) are not understood by gen_fields.py")
        type_ = self.type_spec()
        name = self.ident("a member name")
        dims = []
        while self.peek() is not None and self.peek().text == "[":
            self.next()
            size = self.next("an array size")
            if not re.match(r"^[1-9]\d*$", size.text):
                raise IdlError(size.where, f"array size of '{name.text}' must be a positive integer literal, found "
                                           f"'{size.text}' (fastddsgen 2.3 does not compile a constant there)")
            dims.append(int(size.text))
            self.expect("]")
        end = self.next("';'")
        if end.text == ",":
            raise IdlError(end.where, f"one member per declaration, please ('{name.text}, ...'): "
                                      "gen_fields.py reads one declarator")
        if end.text != ";":
            raise IdlError(end.where, f"expected ';' after member '{name.text}', found '{end.text}'")
        return Member(type_, name.text, dims, self.src.member_comment(first, end), first.where)

    def type_spec(self):
        t = self.next("a type")
        if t.text in UNSUPPORTED:
            raise IdlError(t.where, f"member type '{t.text}' is not understood by gen_fields.py")
        words = [t.text]
        if t.text == "unsigned":
            nxt = self.next("short or long")
            if nxt.text not in ("short", "long"):
                raise IdlError(nxt.where, f"expected short or long after unsigned, found '{nxt.text}'")
            words.append(nxt.text)
        if words[-1] == "long" and self.peek() is not None and self.peek().text in ("long", "double"):
            if self.peek().text == "double":
                raise IdlError(t.where, "'long double' is not understood by gen_fields.py")
            words.append(self.next().text)
        if tuple(words) in PRIMITIVES:
            kind, spelled = PRIMITIVES[tuple(words)]
            return ("primitive", kind, spelled)
        if t.text == "string":
            bound = None
            if self.peek() is not None and self.peek().text == "<":
                self.next()
                b = self.next("a string bound")
                if not re.match(r"^[1-9]\d*$", b.text):
                    raise IdlError(b.where, f"string bound must be a positive integer literal, found '{b.text}'")
                bound = int(b.text)
                self.expect(">")
            return ("string", bound)
        # a scoped name: an enum or a struct declared before
        name = t.text
        if name == "::":
            name = self.ident("a type name").text
            absolute = True
        else:
            absolute = False
        while self.peek() is not None and self.peek().text == "::":
            self.next()
            name += "::" + self.ident("a type name").text
        if not re.match(r"^[A-Za-z_]\w*(::[A-Za-z_]\w*)*$", name):
            raise IdlError(t.where, f"expected a type, found '{t.text}'")
        candidates = [name] if absolute else ["::".join([*self.scope[:k], name]) for k in range(len(self.scope), -1, -1)]
        for c in candidates:
            if c in self.model.enums:
                return ("enum", c)
            if c in self.model.structs:
                return ("struct", c)
            if c in self.model.consts:
                raise IdlError(t.where, f"'{name}' is a constant, not a type")
        raise IdlError(t.where, f"unknown type '{name}' (not a primitive, nor an enum or struct declared before: "
                                "typedefs are not understood by gen_fields.py)")


def parse_files(paths, include_dirs):
    model = Model()
    done = set()

    def load(path, chain):
        path = os.path.normpath(path)
        if path in done:
            return
        if path in chain:
            raise IdlError((chain[-1], 0), f"#include cycle through {path}")
        src = Source(path, include_dirs)
        for inc in src.includes:
            load(inc, chain + [path])
        done.add(path)
        model.files.append(path)
        Parser(src, model).parse()

    for p in paths:
        load(p, [])
    return model


# ---- units -----------------------------------------------------------------------------------

def is_unit(word):
    m = UNIT_RE.match(word)
    if not m:
        return False
    return all(sym in UNIT_SYMBOLS for sym in re.findall(r"[A-Za-z]+", word))


def paren_groups(text):
    """(start, end, inner) of every top-level parenthesised group of text, nesting counted."""
    groups, depth, start = [], 0, None
    for i, ch in enumerate(text):
        if ch == "(":
            if depth == 0:
                start = i
            depth += 1
        elif ch == ")" and depth > 0:
            depth -= 1
            if depth == 0:
                groups.append((start, i + 1, text[start + 1:i]))
    return groups


def group_unit(inner, where, member):
    """The unit a parenthesised group gives ("(rad)", "(m, up)", "(ns since the epoch)"), or None."""
    parts = [p.strip() for p in re.split(r"[,;]", inner)]
    first = parts[0].split()[0] if parts[0].split() else ""
    if not is_unit(first):
        return None
    if len(parts) > 1 and all(p and is_unit(p.split()[0]) and len(p.split()) == 1 for p in parts[1:]):
        raise IdlError(where, f"member '{member}': the comment's group '({inner})' lists several units; "
                              "write one unit a group (gen_fields.py cannot tell which applies)")
    return first


def bracket_list(text):
    """The first [...] of text (square brackets, parentheses inside kept), or None."""
    start = text.find("[")
    if start < 0:
        return None
    depth = 0
    for i in range(start + 1, len(text)):
        if text[i] == "(":
            depth += 1
        elif text[i] == ")":
            depth = max(0, depth - 1)
        elif text[i] == "]" and depth == 0:
            return text[start + 1:i]
    return None


def element_units(member, count):
    """Per-element units of an array from its comment's element list, or None (no unit group in it)."""
    inner = bracket_list(member.comment)
    if inner is None:
        return None
    items, units, pending = [], [], 0
    pos = 0
    any_unit = False
    for start, end, group in paren_groups(inner):
        names = [w for w in re.split(r"[\s,]+", inner[pos:start]) if w]
        items += names
        pending += len(names)
        u = group_unit(group, member.where, member.name)
        if u is not None:
            any_unit = True
            if pending == 0:
                raise IdlError(member.where, f"member '{member.name}': unit group '({group})' in the element list "
                                             "follows no element name")
            units += [u] * pending
            pending = 0
        pos = end
    tail = [w for w in re.split(r"[\s,]+", inner[pos:]) if w]
    items += tail
    pending += len(tail)
    if not any_unit:
        return None
    if len(items) != count:
        raise IdlError(member.where, f"member '{member.name}': its element list [{inner}] names {len(items)} "
                                     f"elements, the array has {count}")
    if pending:
        raise IdlError(member.where, f"member '{member.name}': the last {pending} element(s) of [{inner}] have no "
                                     "unit group after them")
    return units


def suffix_unit(name):
    for suffix, unit in sorted(NAME_SUFFIX_UNITS.items(), key=lambda kv: -len(kv[0])):
        if name.endswith(suffix) and len(name) > len(suffix):
            return unit
    return None


def member_units(member, count):
    """One unit per element of the member (count of them; "" when none)."""
    suffix = suffix_unit(member.name)
    per_element = element_units(member, count) if member.dims else None
    if per_element is not None:
        if suffix is not None and any(u != suffix for u in per_element):
            raise IdlError(member.where, f"member '{member.name}': its name says {suffix}, its comment "
                                         f"{sorted(set(per_element))}")
        return per_element
    unit = None
    for _, _, group in paren_groups(member.comment):
        unit = group_unit(group, member.where, member.name)
        if unit is not None:
            break
    if unit is not None and suffix is not None and unit != suffix:
        raise IdlError(member.where, f"member '{member.name}': its name says {suffix}, its comment ({unit})")
    return [unit or suffix or ""] * count


# ---- flattening ------------------------------------------------------------------------------

def product(dims):
    n = 1
    for d in dims:
        n *= d
    return n


def indexes(dims):
    """Every index tuple of an array of these dims, row-major."""
    if not dims:
        return [()]
    return [(i, *rest) for i in range(dims[0]) for rest in indexes(dims[1:])]


def flatten(model, struct, prefix="", stack=()):
    """The scalar fields of a struct: dicts with name, type, unit, kind, member, size, index, path."""
    if struct.scoped in stack:
        raise IdlError(struct.where, f"struct {struct.scoped} contains itself")
    fields = []
    for m in struct.members:
        count = product(m.dims)
        units = member_units(m, count)
        for k, idx in enumerate(indexes(m.dims)):
            name = prefix + m.name + "".join(f"[{i}]" for i in idx)
            kind_ = m.type[0]
            if kind_ == "struct":
                if m.comment and any(group_unit(g, m.where, m.name) for _, _, g in paren_groups(m.comment)):
                    raise IdlError(m.where, f"member '{m.name}' is a struct: its units are its own members'")
                fields += flatten(model, model.structs[m.type[1]], name + ".", stack + (struct.scoped,))
                continue
            if kind_ == "primitive":
                kind, spelled = m.type[1], m.type[2]
            elif kind_ == "string":
                kind, spelled = "kString", "string" if m.type[1] is None else f"string<{m.type[1]}>"
            else:
                kind, spelled = "kEnum", m.type[1]
            if kind in ("kString", "kEnum", "kBool") and units[k]:
                raise IdlError(m.where, f"member '{m.name}' ({spelled}) has a unit ({units[k]})")
            fields.append({"name": name, "type": spelled, "unit": units[k], "kind": kind,
                           "member": prefix + m.name, "size": count, "index": k})
    return fields


def tables(model):
    out = []
    for s in model.order:
        fields = flatten(model, s)
        seen = {}
        for f in fields:
            if f["name"] in seen:
                raise IdlError(s.where, f"two fields of {s.scoped} are named {f['name']}")
            seen[f["name"]] = f
        out.append((s, fields))
    return out


# ---- C++ ---------------------------------------------------------------------------------------

def cpp_str(s):
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def short(scoped):
    return scoped.split("::")[-1]


def namespace_of(scoped):
    return "::".join(scoped.split("::")[:-1])


def index_name(member_path):
    return member_path.replace(".", "_").replace("[", "_").replace("]", "")


def emit_table_header(model, tabs, idl_names):
    ns_set = {namespace_of(s.scoped) for s, _ in tabs} | {namespace_of(e) for e in model.enums}
    if len(ns_set) != 1:
        raise IdlError((model.files[0], 1), f"every struct and enum must be in one module path, found {sorted(ns_set)}")
    ns = ns_set.pop()
    L = []
    w = L.append
    w(f"// Generated by idl/gen_fields.py from {' '.join(idl_names)}: do not edit, do not commit.")
    w("// The field table of every IDL struct (docs/recording.md, \"Field names\"): no Fast DDS needed.")
    w("#pragma once")
    w("#include <array>")
    w("#include <cstddef>")
    w("#include <string_view>")
    w("")
    w(f"namespace {ns}::fields {{")
    w("")
    w("/// How an element is held: bool, a signed or unsigned integer, a floating-point number, an enum, a string.")
    w("enum class Kind { kBool, kInt, kUint, kReal, kEnum, kString };")
    w("")
    w("/// One scalar element of a message. Names: a nested struct's members joined by '.', array")
    w("/// elements indexed with [i] (\"header.step\", \"x[6]\").")
    w("struct Field {")
    w("  const char* name;    ///< the one name every tool uses")
    w("  const char* type;    ///< IDL type of the element: \"double\", \"unsigned long long\", \"string<32>\", an enum's scoped name")
    w("  const char* unit;    ///< from the IDL comment or the member name's suffix; \"\" when none")
    w("  Kind kind;")
    w("  const char* member;  ///< the IDL member it belongs to (\"header.step\", \"x\")")
    w("  std::size_t size;    ///< elements of that member (1: not an array)")
    w("  std::size_t index;   ///< this element's index in it (row-major)")
    w("};")
    w("")
    w("/// A struct's fields in IDL order, with its fully scoped name and the IDL file it comes from.")
    w("struct Table {")
    w("  const char* name;")
    w("  const char* idl_file;")
    w("  const Field* fields;")
    w("  std::size_t size;")
    w("  constexpr const Field* begin() const { return fields; }")
    w("  constexpr const Field* end() const { return fields + size; }")
    w("  constexpr const Field& operator[](std::size_t i) const { return fields[i]; }")
    w("  /// The index of the field named `field`, or size when there is none.")
    w("  constexpr std::size_t find(std::string_view field) const {")
    w("    for (std::size_t i = 0; i < size; ++i)")
    w("      if (field == fields[i].name) return i;")
    w("    return size;")
    w("  }")
    w("};")
    w("")
    for e in model.enums.values():
        w(f"/// enum {e.scoped}: its enumerators (value i is kEnumerators[i]).")
        w(f"struct {short(e.scoped)} {{")
        w(f"  static constexpr const char* kName = {cpp_str(e.scoped)};")
        w(f"  static constexpr std::array<const char*, {len(e.enumerators)}> kEnumerators{{"
          f"{', '.join(cpp_str(x) for x in e.enumerators)}}};")
        w("};")
        w("")
    for s, fields in tabs:
        w(f"/// struct {s.scoped} ({os.path.basename(s.file)}): {len(fields)} fields.")
        w(f"struct {short(s.scoped)} {{")
        w(f"  static constexpr const char* kName = {cpp_str(s.scoped)};")
        w(f"  static constexpr const char* kIdlFile = {cpp_str(os.path.basename(s.file))};")
        w(f"  static constexpr std::size_t kSize = {len(fields)};")
        w("  static constexpr std::array<Field, kSize> kFields{{")
        for f in fields:
            w(f"      {{{cpp_str(f['name'])}, {cpp_str(f['type'])}, {cpp_str(f['unit'])}, Kind::{f['kind']}, "
              f"{cpp_str(f['member'])}, {f['size']}, {f['index']}}},")
        w("  }};")
        w("  /// kFields index of each member's first element (a nested member: its path with '_').")
        w("  struct Index {")
        firsts = {}
        for i, f in enumerate(fields):
            path = f["member"]
            parts = path.split(".")
            for k in range(1, len(parts) + 1):  # also the nested struct members themselves
                firsts.setdefault(".".join(parts[:k]), i)
        idents = {}
        for path, i in firsts.items():
            ident = index_name(re.sub(r"\[\d+\]", lambda m: "_" + m.group(0)[1:-1], path))
            if ident in idents and idents[ident] != path:
                raise IdlError(s.where, f"{s.scoped}: members {idents[ident]} and {path} both give the index name {ident}")
            idents[ident] = path
            w(f"    static constexpr std::size_t {ident} = {i};")
        w("  };")
        w("};")
        w("")
    w("/// Every struct's table, in IDL order.")
    w(f"inline constexpr std::array<Table, {len(tabs)}> kTables{{{{")
    for s, _ in tabs:
        n = short(s.scoped)
        w(f"    {{{n}::kName, {n}::kIdlFile, {n}::kFields.data(), {n}::kSize}},")
    w("}};")
    w("")
    w("/// The table of the struct with this fully scoped name, or nullptr.")
    w("constexpr const Table* findTable(std::string_view scoped_name) {")
    w("  for (const Table& t : kTables)")
    w("    if (scoped_name == t.name) return &t;")
    w("  return nullptr;")
    w("}")
    w("")
    w(f"}}  // namespace {ns}::fields")
    return "\n".join(L) + "\n"


def emit_visit_header(model, tabs, idl_names):
    ns = namespace_of(tabs[0][0].scoped)
    L = []
    w = L.append
    w(f"// Generated by idl/gen_fields.py from {' '.join(idl_names)}: do not edit, do not commit.")
    w("// The field visitor of every fastddsgen-generated struct (docs/recording.md, \"Field names\").")
    w("#pragma once")
    w("#include <cstddef>")
    w("#include <string_view>")
    w("#include <type_traits>")
    w("")
    w("#include \"fcs/msg/field_table.hpp\"")
    # The structs only (Fast CDR): fcs_sim includes this without linking Fast DDS, whose headers
    # define static objects it would have to construct. The PubSubTypes are declared only: their
    # users include NAMEPubSubTypes.h (fcs::idl).
    for f in model.files:
        w(f"#include \"fcs/msg/{os.path.splitext(os.path.basename(f))[0]}.h\"")
    w("")
    w(f"namespace {ns} {{")
    w("")
    for s, _ in tabs:
        w(f"class {short(s.scoped)}PubSubType;")
    w("")
    w("/// TypeInfo<T>: the field table (Fields) and the fastddsgen PubSubType of struct T (declared here).")
    w("template <class T>")
    w("struct TypeInfo;")
    for s, _ in tabs:
        n = short(s.scoped)
        w(f"template <>")
        w(f"struct TypeInfo<{n}> {{")
        w(f"  using Type = {n};")
        w(f"  using Fields = fields::{n};")
        w(f"  using PubSubType = {n}PubSubType;")
        w(f"  static constexpr const char* kName = fields::{n}::kName;")
        w("};")
    w("")
    w("/// The field table of struct T.")
    w("template <class T>")
    w("constexpr fields::Table fieldTable() {")
    w("  using F = typename TypeInfo<T>::Fields;")
    w("  return {F::kName, F::kIdlFile, F::kFields.data(), F::kSize};")
    w("}")
    w("")
    w("/// Calls f(TypeInfo<T>{}) for the struct whose fully scoped name this is; false when none is.")
    w("template <class F>")
    w("bool visitType(std::string_view scoped_name, F&& f) {")
    for s, _ in tabs:
        w(f"  if (scoped_name == TypeInfo<{short(s.scoped)}>::kName) return f(TypeInfo<{short(s.scoped)}>{{}}), true;")
    w("  return false;")
    w("}")
    w("")
    w("/// The IDL name of an enumerator (\"MODE_NOMINAL\"), or nullptr for a value outside the enum.")
    for e in model.enums.values():
        n = short(e.scoped)
        w(f"inline const char* enumeratorName({n} e) {{")
        w(f"  const auto i = static_cast<std::size_t>(e);")
        w(f"  return i < fields::{n}::kEnumerators.size() ? fields::{n}::kEnumerators[i] : nullptr;")
        w("}")
    w("/// The enumerator of this IDL name; false when there is none.")
    for e in model.enums.values():
        n = short(e.scoped)
        w(f"inline bool enumeratorFromName(std::string_view name, {n}& e) {{")
        w(f"  for (std::size_t i = 0; i < fields::{n}::kEnumerators.size(); ++i)")
        w(f"    if (name == fields::{n}::kEnumerators[i]) return e = static_cast<{n}>(i), true;")
        w("  return false;")
        w("}")
    w("/// Number of enumerators of enum E.")
    w("template <class E>")
    w("constexpr std::size_t enumeratorCount();")
    for e in model.enums.values():
        n = short(e.scoped)
        w(f"template <>")
        w(f"constexpr std::size_t enumeratorCount<{n}>() {{ return fields::{n}::kEnumerators.size(); }}")
    w("")
    w("namespace fields_detail {")
    # declarations first: a struct's visitor calls those of its nested structs
    for const in (True, False):
        for s, _ in tabs:
            c = "const " if const else ""
            w(f"template <class V>")
            w(f"void visitAt(const fields::Field* f, {c}{short(s.scoped)}& m, V& v);")
    for const in (True, False):
        for s, fields in tabs:
            c = "const " if const else ""
            w("template <class V>")
            w(f"void visitAt(const fields::Field* f, {c}{short(s.scoped)}& m, V& v) {{")
            offset = 0
            for m in s.members:
                count = product(m.dims)
                sub = len(flatten(model, model.structs[m.type[1]])) if m.type[0] == "struct" else 1
                if not m.dims:
                    if m.type[0] == "struct":
                        w(f"  visitAt(f + {offset}, m.{m.name}(), v);")
                    else:
                        w(f"  v(f[{offset}], m.{m.name}());")
                else:
                    loops, access, flat = [], f"m.{m.name}()", []
                    for d, size in enumerate(m.dims):
                        loops.append(f"for (std::size_t i{d} = 0; i{d} < {size}; ++i{d})")
                        access += f"[i{d}]"
                    stride = 1
                    for d in range(len(m.dims) - 1, -1, -1):
                        flat.insert(0, f"i{d}" if stride == 1 else f"i{d} * {stride}")
                        stride *= m.dims[d]
                    k = " + ".join(flat)
                    body = (f"visitAt(f + {offset} + ({k}) * {sub}, {access}, v);" if m.type[0] == "struct"
                            else f"v(f[{offset} + {k}], {access});")
                    w("  " + " ".join(loops) + " " + body)
                offset += count * sub
            assert offset == len(fields)
            w("}")
    w("}  // namespace fields_detail")
    w("")
    w("/// Calls v(field, value) for every scalar element of m in IDL order (arrays flattened, nested")
    w("/// structs by path): `field` is its fields::Field, `value` the element as the message holds it")
    w("/// (a const value or reference here; a reference to set in the mutable overload below).")
    for s, _ in tabs:
        n = short(s.scoped)
        w("template <class V>")
        w(f"void visitFields(const {n}& m, V&& v) {{ fields_detail::visitAt(fields::{n}::kFields.data(), m, v); }}")
    w("/// The mutable variant: `value` is a reference to the element, for parsing into m.")
    for s, _ in tabs:
        n = short(s.scoped)
        w("template <class V>")
        w(f"void visitFields({n}& m, V&& v) {{ fields_detail::visitAt(fields::{n}::kFields.data(), m, v); }}")
    w("")
    w(f"}}  // namespace {ns}")
    return "\n".join(L) + "\n"


def write(path, text):
    """Writes path whole or not at all (a build stopped midway leaves no half header)."""
    os.makedirs(os.path.dirname(path), exist_ok=True)
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("idl", nargs="+")
    ap.add_argument("-I", dest="include_dirs", action="append", default=[])
    mode = ap.add_mutually_exclusive_group(required=True)
    mode.add_argument("--out-dir")
    mode.add_argument("--list", action="store_true")
    mode.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    try:
        model = parse_files(a.idl, a.include_dirs)
        if not model.order:
            raise IdlError((a.idl[0], 1), "no struct found")
        tabs = tables(model)
        if a.list:
            for s, fields in tabs:
                for f in fields:
                    print(s.scoped, f["name"], f["type"], f["unit"] or "-")
        elif a.json:
            print(json.dumps({s.scoped: fields for s, fields in tabs}, indent=1))
        else:
            names = [os.path.basename(f) for f in model.files]
            table = emit_table_header(model, tabs, names)
            visit = emit_visit_header(model, tabs, names)
            write(os.path.join(a.out_dir, "fcs", "msg", "field_table.hpp"), table)
            write(os.path.join(a.out_dir, "fcs", "msg", "fields.hpp"), visit)
    except IdlError as e:
        print(f"gen_fields.py: error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
