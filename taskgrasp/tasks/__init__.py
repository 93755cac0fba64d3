"""Task models: simulated demonstrations, task wrench clusters (TWC), task motion sequences
(TMS), sampling and distribution studies (dissertation chapter 3)."""
