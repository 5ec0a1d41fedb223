"""A small Pygments lexer for LAMMPS input scripts, for the code blocks of these pages
(``.. code-block:: LAMMPS``).

LAMMPS reads a script line by line: the first word is the command, the rest are its
arguments; ``#`` starts a comment (outside quotes), ``&`` at the end continues the line,
``$x``, ``${name}`` and ``$(expression)`` are substituted, and ``v_``, ``c_``, ``f_``
prefix references to variables, computes and fixes.  The lexer marks exactly these; it
never emits an error token, so Sphinx never falls back to plain text.
"""

from pygments.lexer import RegexLexer, bygroups
from pygments.token import Comment, Keyword, Name, Number, Operator, Punctuation, String, Text, Whitespace

_NUMBER = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?(?![\w.])"
_SUBST = r"\$(?:\{[^}\n]*\}|\w)"


class LAMMPSLexer(RegexLexer):
    name = "LAMMPS"
    aliases = ["lammps"]
    filenames = ["in.*", "*.lmp"]

    tokens = {
        # start of a line: blank, comment, or a command word
        "root": [
            (r"[ \t]+", Whitespace),
            (r"\n", Whitespace),
            (r"#.*?$", Comment.Single),
            (r"[A-Za-z_][\w/.-]*", Keyword, "args"),
            (r".", Text, "args"),
        ],
        # the arguments of a command, to the end of the line
        "args": [
            (r"&[ \t]*\n", Punctuation),                 # continuation: stay in the command
            (r"\n", Whitespace, "#pop"),
            (r"[ \t]+", Whitespace),
            (r"#.*?$", Comment.Single),
            (r'"""', String, "triple"),
            (r'"', String, "dquote"),
            (r"'[^'\n]*'", String),
            (r"\$\(", String.Interpol, "immediate"),
            (_SUBST, Name.Variable),
            (r"\b[vcfd]_[\w/]+(?:\[[\d*]+\])?", Name.Variable),
            (_NUMBER, Number),
            (r"(\*|INF|EDGE|NULL)(?=\s|$)", Name.Constant),
            (r"[A-Za-z_][\w/.\-]*", Text),
            (r"[=<>!&|+\-*/^%]+", Operator),
            (r".", Text),
        ],
        "dquote": [
            (r'"', String, "#pop"),
            (r"\$\(", String.Interpol, "immediate"),
            (_SUBST, String.Interpol),
            (r"\n", String),
            (r'[^"$\n]+', String),
            (r"\$", String),
        ],
        "triple": [
            (r'"""', String, "#pop"),
            (r"\$\(", String.Interpol, "immediate"),
            (_SUBST, String.Interpol),
            (r'[^"$]+', String),
            (r'["$]', String),
        ],
        # $(expression): an immediate variable, evaluated when the line is read
        "immediate": [
            (r"\(", String.Interpol, "#push"),
            (r"\)", String.Interpol, "#pop"),
            (r"[^()\n]+", String.Interpol),
            (r"\n", String.Interpol),
        ],
    }


def setup(app):
    app.add_lexer("LAMMPS", LAMMPSLexer)
    app.add_lexer("lammps", LAMMPSLexer)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
