"""Task models: simulated demonstrations, task wrench clusters (TWC), task motion sequences
(TMS), sampling and distribution studies (dissertation chapter 3); tasks given as wrench
specifications for any object (:mod:`.wrench_spec`) and the explicit mapping of a task onto
another object (:mod:`.mapping`)."""
