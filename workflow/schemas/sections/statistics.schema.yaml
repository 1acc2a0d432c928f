# JSON Schema (YAML) for config/sections/statistics.yaml -- ANOVA / Tukey (hapsal.statistics.anova;
# Section 3.2.2.1.1).
$schema: "https://json-schema.org/draft/2020-12/schema"
description: "One-way ANOVA with Tukey post-hoc tests and optional repeated-measures ANOVA."
type: object
required: [statistics]
properties:
  statistics:
    type: object
    additionalProperties: false
    required: [alpha, effect_size, rm_correction]
    properties:
      alpha:
        description: "Family-wise level of the Tukey simultaneous confidence intervals."
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
        default: 0.05
      effect_size:
        description: "Effect size reported by pingouin.pairwise_tukey."
        type: string
        enum: [none, cohen, hedges, r, eta_square, odds_ratio, AUC, CLES]
        default: hedges
      rm_correction:
        description: "Report the Greenhouse-Geisser corrected p-value in rm_anova."
        type: boolean
        default: true
