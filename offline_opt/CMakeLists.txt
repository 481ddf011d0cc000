# offline_opt, in layers (each depends only on the ones below it):
#   app/          the offline_opt program: config, runs, reports, header export (cosmos_opt_app)
#   formulation/  the paper's gait NLP, one file per constraint group (cosmos_opt_formulation)
#   ipopt/        the Ipopt binding of the NLP framework (cosmos_opt_ipopt)
#   nlp/          the NLP framework: variables, constraint sets, costs, transcriptions (cosmos_opt_nlp)
#   dynamics/     rigid-body dynamics and its derivatives (cosmos_dyn)
#   sweep/        many gaits as warm-start chains, locally or on Slurm (runs the program)
add_subdirectory(dynamics)
add_subdirectory(nlp)
add_subdirectory(ipopt)
add_subdirectory(formulation)
add_subdirectory(app)
# Sweeps (Python orchestrator): the paths of the programs it runs.
add_subdirectory(sweep)
