"""A second, deliberately simple reading of idl/*.idl, independent of idl/gen_fields.py: the
field names every tool must show, by the one naming rule of docs/recording.md (nested members
joined by '.', array elements indexed [i]). Regular expressions over the comment-free text;
it knows the project's IDL and nothing more (it does not check, it only reads)."""
import re
from pathlib import Path

PRIMITIVE = {"boolean", "octet", "char", "short", "unsigned short", "long", "unsigned long", "long long",
             "unsigned long long", "float", "double", "string"}


def _strip_comments(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def read_idl(idl_dir):
    """{"fcs::msg::Struct": [(member type, member name, [dims]), ...]}, {"fcs::msg::Enum": [enumerators]}."""
    structs, enums = {}, {}
    for path in sorted(Path(idl_dir).glob("*.idl")):
        text = _strip_comments(path.read_text())
        text = re.sub(r"^\s*#.*$", "", text, flags=re.M)
        # The project's files are all `module fcs { module msg { ... }; };`.
        for m in re.finditer(r"\benum\s+(\w+)\s*\{([^}]*)\}", text):
            enums[f"fcs::msg::{m.group(1)}"] = [e.strip() for e in m.group(2).split(",") if e.strip()]
        for m in re.finditer(r"\bstruct\s+(\w+)\s*\{([^}]*)\}", text):
            members = []
            for decl in m.group(2).split(";"):
                decl = " ".join(decl.split())
                if not decl:
                    continue
                d = re.fullmatch(r"(.+?)\s+(\w+)((?:\s*\[\s*\d+\s*\])*)", decl)
                assert d, f"{path}: cannot read '{decl}'"
                dims = [int(x) for x in re.findall(r"\d+", d.group(3))]
                members.append((re.sub(r"<\s*\d+\s*>", "", d.group(1)), d.group(2), dims))
            structs[f"fcs::msg::{m.group(1)}"] = members
    return structs, enums


def _indexes(dims):
    if not dims:
        return [""]
    return [f"[{i}]{rest}" for i in range(dims[0]) for rest in _indexes(dims[1:])]


def field_names(structs, name, prefix=""):
    """The flattened field names of struct `name` (scoped), in IDL order."""
    out = []
    for type_, member, dims in structs[name]:
        for idx in _indexes(dims):
            nested = f"fcs::msg::{type_.split('::')[-1]}"
            if type_ not in PRIMITIVE and nested in structs:
                out += field_names(structs, nested, f"{prefix}{member}{idx}.")
            else:
                out.append(f"{prefix}{member}{idx}")
    return out


def nested_structs(structs, name):
    """Every struct name reaches through its members, itself included."""
    seen = {name}
    for type_, _, _ in structs[name]:
        nested = f"fcs::msg::{type_.split('::')[-1]}"
        if nested in structs and nested not in seen:
            seen |= nested_structs(structs, nested)
    return seen


def topic_table(topics_hpp):
    """[(topic, scoped type)] of kTopicTable in nodes/runtime/include/fcs/runtime/topic_names.hpp."""
    text = Path(topics_hpp).read_text()
    names = dict(re.findall(r'inline constexpr const char\* (kTopic\w+) = "([^"]+)";', text))
    table = text[text.index("kTopicTable[]"):]
    table = table[:table.index("};")]
    return [(names[k], t) for k, t in re.findall(r'\{(kTopic\w+), "([^"]+)"', table)]
