"""The approach (paper Section 5.3) is one type, ``uvmms_physics.approach.Approach``: the
user-facing strings are its values, and no module compares an approach with a literal."""
import json
import re

import pytest

from tests.conftest import ROOT
from uvmms_physics.approach import APPROACHES, COSIM_APPROACHES, Approach


def test_values_are_the_user_facing_strings():
    assert APPROACHES == ("intermediate", "refined", "coarse")
    assert Approach("coarse") is Approach.COARSE and Approach.COARSE == "coarse"
    assert f"{Approach.REFINED}" == "refined" and json.dumps({"a": Approach.INTERMEDIATE}) == '{"a": "intermediate"}'
    assert [a.cosim for a in Approach] == [True, True, False] and not set(COSIM_APPROACHES) & {Approach.COARSE}


def test_parse_names_the_field_and_the_allowed_values():
    assert Approach.parse("refined", allowed=COSIM_APPROACHES) is Approach.REFINED
    with pytest.raises(ValueError, match=r"^approach: expected one of intermediate, refined, got 'coarse'$"):
        Approach.parse("coarse", allowed=COSIM_APPROACHES)
    with pytest.raises(ValueError, match=r"^x\.approach: expected one of intermediate, refined, coarse, got 'fine'$"):
        Approach.parse("fine", "x.approach")


def test_no_module_compares_an_approach_with_a_literal():
    pat = re.compile(r"""approach\w*["'\]]*\s*(==|!=|\bin\b|\bnot in\b)\s*[("']+(coarse|intermediate|refined)""")
    hits = []
    for pkg in ("uvmms", "uvmms_cosim", "uvmms_control", "uvmms_physics", "orchestrator", "fmus",
                "bench", "scripts"):
        for f in (ROOT / pkg).rglob("*.py"):
            for n, line in enumerate(f.read_text().splitlines(), 1):
                if pat.search(line):
                    hits.append(f"{f.relative_to(ROOT)}:{n}: {line.strip()}")
    assert not hits, "\n".join(hits)
    # the pattern finds what it is meant to
    assert pat.search('if payload["approach"] == "coarse":') and pat.search('cosim = approach in ("intermediate",')
