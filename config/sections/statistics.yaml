# Statistics (Section 3.2.2.1.1 task performance): one-way ANOVA with Tukey post-hoc tests,
# optional repeated-measures ANOVA. See src/hapsal/statistics/anova.py.
statistics:
  alpha: 0.05            # family-wise level of the Tukey confidence intervals (95 % CI)
  effect_size: hedges    # pingouin pairwise_tukey effect size column
  rm_correction: true    # report Greenhouse-Geisser corrected p (p_GG_corr) in rm_anova
