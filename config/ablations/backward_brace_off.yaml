# Ablation (issue 12, doc/balance.md "The backward brace (push13)"): the backward brace on the
# spot switched off (on by default at 15 mm since the population evaluation of the merged main:
# backward on the spot 1.375 -> 1.625 N s, doc/balance.md "The backward brace on by default").
capture:
  hold_threshold: 0.0
