# offline_opt: see docs/CONVENTIONS.md
