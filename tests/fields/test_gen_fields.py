#!/usr/bin/env python3
"""idl/gen_fields.py, the generator of the field tables (docs/recording.md):
  (a) its table of the project's IDL equals a second, independent reading of the same files
      (tests/fields/idl_fields.py): every field of every struct, one name each, IDL order;
      units from the comments where the IDL gives them;
  (b) a field added to an IDL file appears in the table and in the visitor with no other
      change; with --fastddsgen and --cxx, a program built on the tools' own code
      (fcs/runtime/field_csv.hpp) against the extended IDL prints it as a column;
  (c) IDL it does not understand fails (exit 1) naming FILE:LINE and what it met, and writes nothing."""
import argparse
import json
import shutil
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from idl_fields import field_names, read_idl  # noqa: E402

ARGS = None
REPO = Path(__file__).resolve().parents[2]


def generate(idl_dir, *mode):
    files = sorted(str(p) for p in Path(idl_dir).glob("*.idl"))
    return subprocess.run([sys.executable, ARGS.generator, *mode, "-I", str(idl_dir), *files],
                          capture_output=True, text=True, timeout=60)


def table(idl_dir):
    p = generate(idl_dir, "--json")
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


class TheTableIsTheIdl(unittest.TestCase):
    def test_every_field_of_every_struct_one_name_each(self):
        structs, _ = read_idl(ARGS.idl_dir)
        got = table(ARGS.idl_dir)
        self.assertEqual(sorted(got), sorted(structs), "the structs")
        total = 0
        for name in structs:
            want = field_names(structs, name)
            self.assertEqual([f["name"] for f in got[name]], want, name)
            self.assertEqual(len(set(want)), len(want), f"{name}: a name twice")
            total += len(want)
        print(f"\n{len(structs)} structs, {total} fields: the generated table equals the IDL read independently")

    def test_types_kinds_and_array_sizes(self):
        got = {s: {f["name"]: f for f in fields} for s, fields in table(ARGS.idl_dir).items()}
        f = got["fcs::msg::PlantTruth"]
        self.assertEqual((f["x[6]"]["type"], f["x[6]"]["kind"], f["x[6]"]["member"], f["x[6]"]["size"],
                          f["x[6]"]["index"]), ("double", "kReal", "x", 12, 6))
        self.assertEqual((f["header.step"]["type"], f["header.step"]["kind"]), ("long long", "kInt"))
        self.assertEqual(f["delta_cmd_stamp_ns"]["kind"], "kUint")
        h = got["fcs::msg::NodeHealth"]
        self.assertEqual((h["node"]["type"], h["node"]["kind"]), ("string<32>", "kString"))
        self.assertEqual((h["state"]["type"], h["state"]["kind"]), ("fcs::msg::NodeState", "kEnum"))
        e = got["fcs::msg::StateEstimate"]
        self.assertEqual([e[n]["kind"] for n in ("valid", "updated", "outlier", "outliers")],
                         ["kBool", "kBool", "kBool", "kUint"])
        self.assertEqual(got["fcs::msg::FaultCommand"]["fault.kind"]["type"], "fcs::msg::FaultKindMsg")

    def test_units_from_the_comments(self):
        got = {s: {f["name"]: f["unit"] for f in fields} for s, fields in table(ARGS.idl_dir).items()}
        truth = got["fcs::msg::PlantTruth"]
        # the element list of x: [pn pe pd (m, NED), u v w (m/s, body), phi theta psi (rad), p q r (rad/s, body)]
        self.assertEqual([truth[f"x[{i}]"] for i in range(12)], ["m"] * 3 + ["m/s"] * 3 + ["rad"] * 3 + ["rad/s"] * 3)
        self.assertEqual((truth["t_s"], truth["V_mps"], truth["thrust_N"], truth["header.stamp_ns"]),
                         ("s", "m/s", "N", "ns"))
        self.assertEqual(truth["header.seq"], "")
        est = got["fcs::msg::StateEstimate"]
        self.assertEqual([est[f"x_hat[{i}]"] for i in range(5)], ["rad"] * 2 + ["rad/s"] * 3)
        self.assertEqual([est[f"P_diag[{i}]"] for i in range(5)], ["rad^2"] * 2 + ["rad^2/s^2"] * 3)
        self.assertEqual((est["nis"], est["valid"]), ("", ""))
        status = got["fcs::msg::ControllerStatus"]
        self.assertEqual((status["y_c[0]"], status["ydot_c[2]"], status["zeta1[0]"]), ("rad", "rad/s", ""))
        self.assertEqual(got["fcs::msg::SensorSample"]["h_m"], "m")  # "(m, up)"
        self.assertEqual(got["fcs::msg::NodeHealth"]["lateness_max_s"], "s")  # "(s; realtime timer nodes)"


def extended_idl(tmp):
    """A copy of idl/ whose StateEstimate has one more field: double extra_m (m)."""
    idl = Path(tmp) / "idl"
    shutil.copytree(ARGS.idl_dir, idl, ignore=shutil.ignore_patterns("*.py", "*.txt"))
    est = idl / "estimate.idl"
    text = est.read_text()
    anchor = "  unsigned long long outliers;"
    assert anchor in text
    est.write_text(text.replace(anchor, "  double extra_m;             // added by the test (m)\n" + anchor))
    return idl


class AnAddedFieldReachesTheTools(unittest.TestCase):
    def test_the_table_and_the_visitor_have_it(self):
        with tempfile.TemporaryDirectory() as tmp:
            idl = extended_idl(tmp)
            before = [f["name"] for f in table(ARGS.idl_dir)["fcs::msg::StateEstimate"]]
            got = {f["name"]: f for f in table(idl)["fcs::msg::StateEstimate"]}
            after = list(got)
            at = before.index("outliers")  # the test inserts extra_m just before it
            self.assertEqual(after, before[:at] + ["extra_m"] + before[at:])
            self.assertEqual((got["extra_m"]["type"], got["extra_m"]["unit"]), ("double", "m"))
            structs, _ = read_idl(idl)
            self.assertEqual(after, field_names(structs, "fcs::msg::StateEstimate"))
            p = generate(idl, "--out-dir", str(Path(tmp) / "gen"))
            self.assertEqual(p.returncode, 0, p.stderr)
            visit = (Path(tmp) / "gen" / "fcs" / "msg" / "fields.hpp").read_text()
            self.assertIn(f"v(f[{after.index('extra_m')}], m.extra_m());", visit)
            tab = (Path(tmp) / "gen" / "fcs" / "msg" / "field_table.hpp").read_text()
            self.assertIn('{"extra_m", "double", "m", Kind::kReal, "extra_m", 1, 0},', tab)

    def test_a_program_on_the_tools_code_prints_it_with_no_change(self):
        """fastddsgen and gen_fields.py on the extended IDL, then a program that writes a StateEstimate
        with fcs_record's and fcs_echo's own functions (field_csv.hpp): extra_m is a column."""
        if not (ARGS.fastddsgen and ARGS.cxx):
            self.skipTest("needs --fastddsgen and --cxx (a build with FCS_BUILD_DDS)")
        with tempfile.TemporaryDirectory() as tmp:
            idl = extended_idl(tmp)
            gen = Path(tmp) / "gen"
            msg = gen / "fcs" / "msg"
            msg.mkdir(parents=True)
            files = sorted(str(p) for p in idl.glob("*.idl"))
            subprocess.run([ARGS.fastddsgen, "-cs", "-replace", "-d", str(msg), "-I", str(idl), *files], cwd=msg,
                           check=True, capture_output=True, timeout=120)
            p = generate(idl, "--out-dir", str(gen))
            self.assertEqual(p.returncode, 0, p.stderr)
            main = Path(tmp) / "main.cpp"
            main.write_text(r'''
#include <cstdio>
#include "fcs/runtime/field_csv.hpp"
// Fills every double with 0.5 * its index, prints fcs_record's header and row of the sample.
int main() {
  fcs::msg::StateEstimate m;
  std::size_t i = 0;
  fcs::msg::visitFields(m, [&](const fcs::msg::fields::Field&, auto& v) {
    if constexpr (std::is_floating_point_v<std::decay_t<decltype(v)>>) v = 0.5 * static_cast<double>(i);
    ++i;
  });
  std::string row;
  fcs::runtime::appendCsvRow(row, m);
  std::printf("%s\n%s\n", fcs::runtime::csvHeader<fcs::msg::StateEstimate>().c_str(), row.c_str());
}
''')
            exe = Path(tmp) / "extended"
            sources = [str(main), *sorted(str(p) for p in msg.glob("*.cxx"))]
            c = subprocess.run([ARGS.cxx, "-std=c++17", "-w", "-O0", "-I", str(gen), "-I", str(msg), "-I",
                                str(REPO / "nodes" / "runtime" / "include"), *sources, "-o", str(exe), "-lfastrtps",
                                "-lfastcdr"], capture_output=True, text=True, timeout=600)
            self.assertEqual(c.returncode, 0, c.stderr[-4000:])
            out = subprocess.run([str(exe)], capture_output=True, text=True, check=True, timeout=30).stdout.split("\n")
            header, row = out[0].split(","), out[1].split(",")
            self.assertIn("extra_m", header)
            k = header.index("extra_m")
            self.assertEqual(float(row[k]), 0.5 * k)
            print(f"\nextended StateEstimate through field_csv.hpp: column {k + 1} of {len(header)} is extra_m = {row[k]}")


BAD = {
    # name: (IDL text, line, words of the message)
    "sequence": ("module fcs { module msg {\nstruct S {\n  sequence<double> v;\n};\n}; };\n", 3, "'sequence'"),
    "typedef": ("module fcs { module msg {\ntypedef double D;\n}; };\n", 2, "'typedef'"),
    "union": ("module fcs { module msg {\nunion U switch (long) { case 1: double a; };\n}; };\n", 2, "'union'"),
    "annotation": ("module fcs { module msg {\nstruct S {\n  @key long id;\n};\n}; };\n", 3, "annotations"),
    "two_declarators": ("module fcs { module msg {\nstruct S {\n  double a, b;\n};\n}; };\n", 3,
                        "one member per declaration"),
    "const_array_size": ("module fcs { module msg {\nconst long N = 3;\nstruct S {\n  double a[N];\n};\n}; };\n", 4,
                         "positive integer literal"),
    "unknown_type": ("module fcs { module msg {\nstruct S {\n  Foo f;\n};\n}; };\n", 3, "unknown type 'Foo'"),
    "pragma": ("#pragma once\nmodule fcs { module msg {\nstruct S { double a; };\n}; };\n", 1, "#pragma once"),
    "several_units": ("module fcs { module msg {\nstruct S {\n  double a;  // either (rad, m)\n};\n}; };\n", 3,
                      "lists several units"),
    "unit_against_name": ("module fcs { module msg {\nstruct S {\n  double t_s;  // time (m)\n};\n}; };\n", 3,
                          "its name says s"),
    "element_list": ("module fcs { module msg {\nstruct S {\n  double v[3];  // [a b (m)]\n};\n}; };\n", 3,
                     "names 2 elements, the array has 3"),
    "unit_on_bool": ("module fcs { module msg {\nstruct S {\n  boolean ok;  // (s)\n};\n}; };\n", 3, "has a unit"),
    "inheritance": ("module fcs { module msg {\nstruct A { double a; };\nstruct B : A { double b; };\n}; };\n", 3,
                    "inheritance"),
    "missing_include": ('#include "nope.idl"\nmodule fcs { module msg {\nstruct S { double a; };\n}; };\n', 1,
                        "not found"),
    "unclosed": ("module fcs { module msg {\nstruct S {\n  double a;\n", 3, "unexpected end of file"),
}


class UnknownIdlFailsTheBuild(unittest.TestCase):
    def test_each_case_names_file_line_and_what(self):
        for case, (text, line, words) in BAD.items():
            with self.subTest(case=case), tempfile.TemporaryDirectory() as tmp:
                idl = Path(tmp) / f"{case}.idl"
                idl.write_text(text)
                out = Path(tmp) / "gen"
                p = subprocess.run([sys.executable, ARGS.generator, "--out-dir", str(out), str(idl)],
                                   capture_output=True, text=True, timeout=60)
                self.assertEqual(p.returncode, 1, p.stderr)
                self.assertIn(f"{idl}:{line}:", p.stderr)
                self.assertIn(words, p.stderr)
                self.assertFalse(out.exists(), "it wrote a header")

    def test_the_project_idl_is_understood(self):
        p = generate(ARGS.idl_dir, "--list")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("fcs::msg::PlantTruth x[6] double rad", p.stdout.splitlines())


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--generator", default=str(REPO / "idl" / "gen_fields.py"))
    parser.add_argument("--idl-dir", default=str(REPO / "idl"))
    parser.add_argument("--fastddsgen", help="for the compiled check of an added field")
    parser.add_argument("--cxx", help="C++ compiler, for the compiled check of an added field")
    ARGS, rest = parser.parse_known_args()
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
