"""Code hashes (nlsph.pipeline.codehash): every import of a job's modules is followed, wherever
it is written, so that an edit to any imported file reruns the job."""

from __future__ import annotations

import ast

from nlsph.pipeline import codehash

NESTED = '''
import a0
class K:
    import a1
    def f(self):
        from a2 import x
        try:
            import a3
        except ImportError:
            import a4
        else:
            import a5
        finally:
            import a6
        with open("f") as fh:
            import a7
        for _ in ():
            pass
        else:
            import a8
        while False:
            import a9
async def g():
    async with h():
        import b0
    async for _ in h():
        import b1
if True:
    import b2
else:
    import b3
match 1:
    case 1:
        import b4
try:
    pass
except* ValueError:
    import b5
'''


def _walked(tree):
    return sorted(ast.dump(n) for n in ast.walk(tree) if isinstance(n, (ast.Import, ast.ImportFrom)))


def _stated(tree):
    return sorted(ast.dump(n) for n in codehash._statements(tree)
                   if isinstance(n, (ast.Import, ast.ImportFrom)))


def test_imports_nested_in_any_statement_are_found():
    tree = ast.parse(NESTED)
    assert len(_walked(tree)) == 16
    assert _stated(tree) == _walked(tree)


def test_every_package_file_gives_the_imports_a_full_walk_gives():
    files = sorted(codehash.SRC.rglob("*.py"))
    assert len(files) > 50
    for f in files:
        tree = ast.parse(f.read_text())
        assert _stated(tree) == _walked(tree), f


def test_closure_follows_imports_inside_functions():
    # dirichlet2d.experiments imports its solver inside _solve_one, the numerics' module
    files = {p.relative_to(codehash.SRC).as_posix() for p in codehash.closure(["nlsph.ch4.dirichlet2d.experiments"])}
    assert {"ch4/dirichlet2d/solver.py", "ch4/dirichlet2d/weights.py", "ch4/__init__.py", "__init__.py"} <= files
