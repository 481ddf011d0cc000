# sim_bridge: see docs/CONVENTIONS.md
