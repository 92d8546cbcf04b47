# Surviving mutants that are equivalent: no input changes the behaviour. One entry per mutant:
# file, line, col (of the mutated node, 0-based, as cosmic-ray gives it), operator (or a list of
# operators, each equivalent for the same reason), code (the line as
# it reads, stripped: an entry whose line has changed is reported stale and no longer counts), reason.
# ./run.sh mutate counts these as "equivalent" and leaves them out of the score.

- file: hand_grasp/monitor/core.py
  line: 188
  col: 15
  operator: [core/ReplaceComparisonOperator_NotEq_Eq, core/ReplaceComparisonOperator_NotEq_Is,
             core/ReplaceComparisonOperator_NotEq_Gt, core/ReplaceComparisonOperator_NotEq_Lt,
             core/ReplaceComparisonOperator_NotEq_IsNot]
  code: 'if raw != t.candidate:'
  reason: >-
    debounce sees two levels only (OK, WARN; ERROR and STALE bypass it; a raw level equal to the
    reported one resets the track), so at a change's first evaluation the candidate is the reported
    level (count 0: updating it changes no count) and later either that or the raw level; a
    comparison false for equal operands (!=, <, >, is not; ==/is never hold, raw != reported) never
    resets a running count, so the count runs as with != (not so >= and <=, which the tests kill)

- file: hand_grasp/monitor/core.py
  line: 265
  col: 44
  operator: [core/ReplaceBinaryOperator_BitAnd_Pow, core/ReplaceBinaryOperator_BitAnd_BitOr,
             core/ReplaceBinaryOperator_BitAnd_LShift, core/ReplaceBinaryOperator_BitAnd_Mul,
             core/ReplaceBinaryOperator_BitAnd_Add]
  code: 'status = S_SINGULAR if code & SINGULAR_MASK and not code & ~SINGULAR_MASK else S_UNDEFINED'
  reason: >-
    code is non-zero here (the configuration is invalid), so code ** | << * + SINGULAR_MASK are all
    truthy, and the second conjunct (no bit outside SINGULAR_MASK) with code != 0 already implies
    code & SINGULAR_MASK (not so ^, -, //, %, >>, which can be 0: not listed)

- file: hand_grasp/bag/metadata.py
  line: 27
  col: 23
  operator: core/NumberReplacer
  code: 'channel_id: int = -1'
  reason: >-
    TopicInfo.channel_id is read nowhere (the writer keeps each file's channel ids in _File.channels,
    repair and the reader use MCAP's own), so its default cannot be observed

- file: hand_grasp/monitor/core.py
  line: 278
  col: 54
  operator: core/ReplaceComparisonOperator_NotEq_IsNot
  code: 'msgs = [r.message for r in results if r.level != OK]'
  reason: >-
    levels are the ints 0..3, which CPython keeps as single objects: `is not OK` is `!= OK`

- file: hand_grasp/monitor/core.py
  line: 345
  col: 51
  operator: core/NumberReplacer
  code: 'self._tracks[i] = _Track(STALE, STALE, 0)'
  reason: >-
    a STALE track's count is never read: the next evaluation's _report takes the branch for a
    reported STALE level, which sets level, candidate and count before anything reads them

- file: hand_grasp/bag/writer.py
  line: 42
  col: 15
  operator: core/NumberReplacer
  occurrence: 1
  code: 'end: int = 0                 # ns, last log time'
  reason: >-
    end = -1 instead of 0: log times are never negative (ns since the epoch, or simulated time from
    0), so max(end, log_time) is the same, and a file without messages still gets max(0, end - 0) = 0

- file: hand_grasp/sim/grasp.py
  line: 114
  col: 21
  operator: core/ReplaceComparisonOperator_Eq_LtE
  code: 'if s % every == 0 or s == n - 1:'
  reason: >-
    s (the step index) is >= 0 and every (a sampling period in steps) > 0, so s % every is in
    [0, every) and "<= 0" holds exactly when "== 0" does (every = 0 raises ZeroDivisionError in both)

- file: hand_grasp/sim/grasp.py
  line: 119
  col: 84
  operator: core/NumberReplacer
  code: 'return GraspRecord(t=np.array([x.t - t0 for x in samples]), f10=np.array([x.f10[0] for x in samples]),'
  occurrence: 39
  reason: >-
    close_on steps with one scalar f10 (profile.f10), which HandSim.step copies to every finger
    (np.full(N_FINGERS, f10)), so each state's f10[0] and f10[-1] are the same value

- file: hand_grasp/sim/quasistatic.py
  line: 48
  col: 41
  operator: core/ReplaceUnaryOperator_Delete_USub
  code: 'for c, s, f, a in zip(in_contact.any(-1).tolist(), speed, np.asarray(f10).tolist(), away):'
  reason: >-
    in_contact is the (fingers, 4) contact mask (HandState.in_contact, 2-D by construction), so its
    last axis is axis 1: any(1) is any(-1)

- file: hand_grasp/monitor/core.py
  line: 456
  col: 16
  operator: core/ReplaceComparisonOperator_Eq_LtE
  code: 'if case == step.C_OUT_OF_RANGE:'
  reason: >-
    the step's cases are C_NO_DATA (0) < C_OUT_OF_RANGE (1) < the others, and case C_NO_DATA has
    returned two lines above, so case <= C_OUT_OF_RANGE holds exactly when case == C_OUT_OF_RANGE

- file: hand_grasp/monitor/core.py
  line: 524
  col: 41
  operator: core/ReplaceComparisonOperator_Eq_Is
  code: 'was_warn = self._tracks[i].level == WARN'
  reason: >-
    a track's level is always one of the module's int constants OK, WARN, ERROR, STALE (0..3; set
    from them in _debounce and at reset), Python ints that CPython keeps as single small-int objects,
    so "is WARN" is "== WARN"

- file: hand_grasp/monitor/step.py
  line: 203
  col: 38
  operator: core/NumberReplacer
  code: 'pts, ang = np.zeros((n, _N_PT, 3, 5)), np.zeros((n, _N_ANG, 5))'
  reason: >-
    the buffer's last axis is a value and its four joint derivatives: kernel.finger writes indexes
    0..4 only (_store_vec, range(5)) and _locations / _jacobian read indexes 0..4 only, so a sixth
    column stays zero and is never read (a shorter axis is not equivalent: writes out of bounds)
