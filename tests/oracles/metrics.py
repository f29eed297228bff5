#!/usr/bin/env python3
"""SciPy cross-check for lgnc's metrics (tests/metrics.rs runs it).

Reads a JSON file (argv[1]) with a signal and the PSD settings, and prints a
JSON object with what SciPy computes from it:
  resampled_160  butter(2, fc/(fs/2)) + filtfilt (default odd padding), then
                 np.interp onto k/160 s (thesis section 2.2.2 pre-processing);
  lumbar_xy      lfilter of the ISO 2631-5 x/y recursion on resampled_160;
  lumbar_xy_foh  the same with coefficients derived afresh: the first-order-hold
                 discretisation at 160 Hz of (2 zeta w s + w^2)/(s^2 + 2 zeta w s + w^2),
                 f_n = 2.125 Hz, zeta = 0.22 (reference note section 1.3);
  compression    lsim of 1/(s^2 + 2 zeta wn s + wn^2) (linear interpolation);
  welch          scipy.signal.welch, periodic Hamming, 50 % overlap, no detrend;
  force          scipy.signal.periodogram with the force window, zero-padded.
Exit status 77 when NumPy or SciPy is missing.
"""
import json
import sys

try:
    import numpy as np
    from scipy import signal
except ImportError as e:  # the Rust test reports this as SKIPPED
    print(f"missing: {e}", file=sys.stderr)
    sys.exit(77)


def band_mean(f, p, band):
    sel = (f >= band[0]) & (f <= band[1])
    return p[sel].tolist(), float(p[sel].mean())


def main():
    with open(sys.argv[1]) as fh:
        inp = json.load(fh)
    fs = inp["fs"]
    x = np.asarray(inp["signal"], dtype=float)
    t = np.arange(len(x)) / fs
    out = {}

    b, a = signal.butter(2, inp["cutoff"] / (fs / 2))
    y = signal.filtfilt(b, a, x)
    t160 = np.arange(inp["n160"]) / 160.0
    r = np.interp(t160, t, y)
    out["resampled_160"] = r.tolist()
    out["lumbar_xy"] = signal.lfilter(
        [0.0192752, 0.00433451, -0.0167763], [1.0, -1.957115, 0.963949], r
    ).tolist()

    w, z = 2 * np.pi * 2.125, 0.22
    bd, ad, _ = signal.cont2discrete(([2 * z * w, w * w], [1.0, 2 * z * w, w * w]), 1 / 160.0,
                                     method="foh")
    out["lumbar_xy_foh"] = signal.lfilter(np.ravel(bd), ad, r).tolist()

    wn, zeta = 52.9, 0.224
    sys_ = signal.lti([1.0], [1.0, 2 * zeta * wn, wn * wn])
    _, d, _ = signal.lsim(sys_, U=x, T=t)
    out["compression"] = d.tolist()

    g = np.asarray(inp["psd_signal_g"], dtype=float)
    nfft, band = inp["nfft"], inp["band"]
    f, p = signal.welch(g, fs=fs, window="hamming", nperseg=nfft, noverlap=nfft // 2,
                        detrend=False, scaling="density")
    out["welch_density"], out["welch_bl"] = band_mean(f, p, band)

    unit, taper = inp["force_unit"], inp["force_taper"]
    w = np.concatenate([np.ones(unit), 0.5 * (1 + np.cos(np.pi * np.arange(taper) / taper))])
    n = max(nfft, len(w))
    f, p = signal.periodogram(g[: len(w)], fs=fs, window=w, nfft=n, detrend=False,
                              scaling="density")
    out["force_density"], out["force_bl"] = band_mean(f, p, band)
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
