"""What the ensemble charts share: the mean of a sample and its standard error (sample
standard deviation, n - 1, over sqrt(n); 0 for one value), as apps/statements.h's Spread."""
import math


def mean_se(values):
    n = len(values)
    m = sum(values) / n
    sd = math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1)) if n > 1 else 0.0
    return m, sd / math.sqrt(n)
