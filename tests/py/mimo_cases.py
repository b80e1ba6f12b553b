"""Section 5.4's TITO examples and an independent evaluation of their elements, shared by the
MIMO tests (test_mimo.py, test_realize.py)."""
import numpy as np

WB = [["12.8*exp(-s)/(16.7s+1)", "-18.9*exp(-3s)/(21s+1)"],
      ["6.6*exp(-7s)/(10.9s+1)", "-19.4*exp(-3s)/(14.4s+1)"]]
EX1 = [["1.2/(2s^0.5+1)", "0.6/(3s^0.7+1)"], ["0.5/(s^0.8+1)", "1.5/(3s^0.6+1)"]]
EX2 = [["12.8*exp(-3s)/(16.7s^0.5+1)", "-18.9*exp(-s)/(21s^0.5+1)"],
       ["6.6*exp(-s)/(10.9s^0.5+1)", "-19.4*exp(-7s)/(14.4s^0.5+1)"]]


def fo(K, T, a, L=0.0):
    """Independent evaluation of K exp(-L s) / (T s^a + 1) (principal branch)."""
    return lambda s: K * np.exp(-L * s) / (T * s ** a + 1.0)


EX1_F = [[fo(1.2, 2, 0.5), fo(0.6, 3, 0.7)], [fo(0.5, 1, 0.8), fo(1.5, 3, 0.6)]]
EX2_F = [[fo(12.8, 16.7, 0.5, 3), fo(-18.9, 21, 0.5, 1)], [fo(6.6, 10.9, 0.5, 1), fo(-19.4, 14.4, 0.5, 7)]]
