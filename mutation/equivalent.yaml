# Surviving mutants that are equivalent: no input changes the behaviour. One entry per mutant:
# file, line, col (of the mutated node, 0-based, as cosmic-ray gives it), operator, code (the line as
# it reads, stripped: an entry whose line has changed is reported stale and no longer counts), reason.
# ./run.sh mutate counts these as "equivalent" and leaves them out of the score.

- file: hand_grasp/monitor/core.py
  line: 188
  col: 15
  operator: core/ReplaceComparisonOperator_NotEq_Eq
  code: 'if raw != t.candidate:'
  reason: >-
    debounce sees two levels only (OK, WARN; ERROR and STALE bypass it), so a raw level other than
    the reported one always differs from a candidate equal to the reported one and the count runs
    the same with or without updating the candidate

- file: hand_grasp/monitor/core.py
  line: 265
  col: 44
  operator: core/ReplaceBinaryOperator_BitAnd_Pow
  code: 'status = S_SINGULAR if code & SINGULAR_MASK and not code & ~SINGULAR_MASK else S_UNDEFINED'
  reason: >-
    code is non-zero here (the configuration is invalid), so code ** SINGULAR_MASK is truthy, and the
    second conjunct (no bit outside SINGULAR_MASK) with code != 0 already implies code & SINGULAR_MASK

- file: hand_grasp/bag/metadata.py
  line: 27
  col: 23
  operator: core/NumberReplacer
  code: 'channel_id: int = -1'
  reason: >-
    TopicInfo.channel_id is read nowhere (the writer keeps each file's channel ids in _File.channels,
    repair and the reader use MCAP's own), so its default cannot be observed
