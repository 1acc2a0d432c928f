# Headline figures reported in the dissertation; compared with ours in
# results/paper_comparison.md. Accuracy in %, BER as a fraction.
hhi:
  trial_split:  # Section 2.5.1-2.5.2 (8 trials train / 4 test per subject)
    FSB: {accuracy: 60.68, ber: 0.34}
    FPB: {accuracy: 68.06, ber: 0.27}
    TSB: {accuracy: 47.92, ber: 0.61}
    TPB: {accuracy: 71.37, ber: 0.34}
    WSB: {accuracy: 78.59, ber: 0.20}
    WPB: {accuracy: 91.02, ber: 0.08}
  loso_WPB: {accuracy: 88.69, ber: 0.094}  # Section 2.5.2, Figure 2.11
  forward_selection:  # Section 2.5.3, Figure 2.12
    25: {accuracy: 91.25, ber: 0.07}
    13: {accuracy: 89.78, ber: 0.09}
    5: {accuracy: 85.66, ber: 0.12}
    4: {accuracy: 69.62, ber: 0.35}
  mdi_top4: [M_ES_tau_y, M_ES_tau_x, M_EE_tau_y, M_TE_tau_x]  # Table 2.4
hri:
  training_WPB: {accuracy: 88.82, ber: 0.11}  # Section 3.2.1.3, Figure 3.7
  reductions_pct:  # Section 3.2.2.1.1
    F_H_AVE: {C3_vs_C1: 42.65, C3_vs_C2: 30.6}
    P_AVE: {C3_vs_C1: 46.27, C3_vs_C2: 4.94}
