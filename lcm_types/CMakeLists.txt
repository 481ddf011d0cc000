# lcm_types: see docs/CONVENTIONS.md
