"""Design studies: parts families, the score of a design on a family, sweeps and an optimiser, with
Dask for scale-out (design/layout.md: design/ calls sim/ and model/).

* parts.py: parts files (config/parts/*.yaml) -> PartsFamily
* spec.py: study specs (config/study.yaml) -> StudySpec
* grasp.py: grasp_part(params, part, f10=...) -> PartResult, the one function that knows how the hand
  reaches rest (today hand_sim's time stepping)
* score.py: evaluate_design (pure), score_table (vectorized), design ids
* sampling.py: grid and Latin-hypercube designs
* runner.py: serial and Dask evaluators, the streamed / resumable results file, the optimiser
* plot.py: the study's PNG
"""
