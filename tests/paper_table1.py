"""The paper's Table 1 at rest (Özdemir, Kılıç, Ünlüsoy 2016; MODEL.md section 8), the numbers
several test modules check the loads against. Not a test module."""

TABLE1_LOADS = (9946.8, 13540.6, 14285.7, 15031.8, 11941.1)   # N, front to rear, each track
TABLE1_T1, TABLE1_TN, TABLE1_PS = 2847.7, 3837.9, 12949.2     # N: front and rear track tensions, P_s
