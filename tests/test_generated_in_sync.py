"""generated/ is exactly what the derivations give now (the same function as `regenerate --check`)."""
from symfold import codegen


def test_generated_is_in_sync():
    problems = codegen.check()
    assert not problems, "generated/ is stale; run `symfold regenerate`:\n" + "\n".join(problems)


def test_every_generated_module_names_its_derivation():
    for name, text in codegen.generate_all().items():
        if name.endswith(".py") and name != "__init__.py":
            assert f"Generated from derivations/{name}" in text
            assert "do not edit" in text
