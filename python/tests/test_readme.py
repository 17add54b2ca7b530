# The README's Python example runs as printed, and prints what its comment
# says (so that the first Python a newcomer reads cannot rot).
import contextlib
import io
import os
import re


def test_the_readmes_example_runs_and_prints_its_comment(repo):
    with open(os.path.join(repo, "README.md")) as f:
        blocks = re.findall(r"```python\n(.*?)```", f.read(), re.S)
    assert len(blocks) == 1, "the README has one Python example"
    code = blocks[0]
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "README.md", "exec"), {})
    printed = out.getvalue().split()
    said = re.search(r"# ([0-9.]+)\.\.\. (\(.*\))", code)
    assert said, "the example's last line says what it prints"
    assert printed[0].startswith(said.group(1)), (printed, said.group(0))
    assert " ".join(printed[1:]) == said.group(2)
