"""What the ensemble charts share: the mean of a sample and its standard error (sample
standard deviation, n - 1, over sqrt(n); 0 for one value), as coupling/spread.h's Spread."""
import math


def mean_se(values):
    n = len(values)
    m = sum(values) / n
    sd = math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1)) if n > 1 else 0.0
    return m, sd / math.sqrt(n)


def pooled(means, ses):
    """Scenes' mean differences and standard errors pooled as a random-effects model
    (DerSimonian and Laird): each scene's true difference drawn from a normal of mean mu and
    spread tau. Returns mu, its standard error, tau, Cochran's Q with its degrees of freedom,
    and the 95 % prediction bound on |a new scene's difference|, |mu| + 1.96 sqrt(tau^2 +
    se(mu)^2)."""
    w = [1 / s ** 2 for s in ses]
    fixed = sum(wi * x for wi, x in zip(w, means)) / sum(w)
    q = sum(wi * (x - fixed) ** 2 for wi, x in zip(w, means))
    df = len(means) - 1
    tau2 = max(0.0, (q - df) / (sum(w) - sum(wi * wi for wi in w) / sum(w)))
    wr = [1 / (s ** 2 + tau2) for s in ses]
    mu = sum(wi * x for wi, x in zip(wr, means)) / sum(wr)
    se_mu = math.sqrt(1 / sum(wr))
    return mu, se_mu, math.sqrt(tau2), q, df, abs(mu) + 1.96 * math.sqrt(tau2 + se_mu ** 2)
