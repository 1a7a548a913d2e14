"""Build-time pages of the documentation site (mkdocs-gen-files): the scenario reference,
generated from the pydantic models (microswim.scenario_reference), and the measures reference,
generated from the measure registry (microswim.analysis.measures), so they cannot drift."""

import mkdocs_gen_files

from microswim import scenario_reference
from microswim.analysis import measures

with mkdocs_gen_files.open("reference/scenario.md", "w") as f:
    f.write(scenario_reference.markdown())

with mkdocs_gen_files.open("reference/measures.md", "w") as f:
    f.write(measures.markdown())
