"""Made-up dogs for the tests, benchmarks and sample files (not shipped in the extension).

``synthetic``: breeds, walks and conditions with known joint curves; ``planting``: their paws
held still through each stance; ``soft_tissue``: skin movement of markers over the bones;
``synthetic_markers``: C3D marker captures of the made-up dogs. They build on the core
(``gait_analogy``), imported from the project root.
"""
