"""A synthetic sensorimotor recognition data set standing in for Caltech-256 (thesis Sect. 5.5).

Ten classes of generated grey-level images (128 × 128 by default). An image shows one "object"
made of 1–4 textured parts in a class-specific spatial layout, on a cluttered background:

* classes differ in **texture** (gratings of several orientations and frequencies, checkerboards,
  dots, rings, cross-hatching, smooth noise, flat tone) and in **layout** (a disk, two bands, two
  blocks, four quadrants, a bar, a diagonal, a frame); some pairs share the textures and differ only
  in where they are (classes 1/2 and 3/4: swapped parts), others share the layout and differ only in
  texture (classes 0/8), so both the sensory and the motor part of a sensorimotor feature matter;
* within a class the object is shifted (±20 px), scaled (0.8–1.2), its texture orientations jitter
  (±20°) and frequencies vary (±15 %), contrast (0.15–0.45) and phase are random, a part may be
  missing (15 %);
* clutter: a smooth-noise background, 2–4 distractor blobs with textures of random classes at
  random places, and pixel noise (σ = 0.08).

The difficulty was set once so that the task is neither trivial nor hopeless (a first version with
less jitter and clutter gave ~90 % accuracy); the claims of the thesis were not consulted for it.

Processing as in Sect. 5.5.2–5.5.3, scaled to the image size: square patches (32 × 32), a gist-like
descriptor — the local energy of an oriented filter bank (complex Gabor filters, 4 orientations × 2
scales, by FFT) averaged over a 2 × 2 grid of cells, plus the mean intensity of the cells, log-
compressed (36 numbers); k-means codebooks (``scipy.cluster.vq.kmeans2``) of 100 sensory
prototypes (from random patch descriptors of training images) and 50 action prototypes (from
random patch positions, snapped to the grid below); every image is described by the feature
prototype at each candidate position of a grid (stride 4) — training samples are drawn from these —
and in particular at the 50 action prototype positions (the recognition features, Sect. 5.5.3).
The filter energies are averaged over 4 × 4 pixel blocks first, so a patch descriptor is a sum of
block values (summed-area table on the block grid).

Everything is determined by the seed. ``python -m data_generators.sensorimotor --out data.npz``
writes a data set; :func:`generate` returns it as an :class:`ebf.recognition.RecognitionData` (the
typed record that :func:`ebf.recognition.evaluate` reads; the file holds its fields).
"""

from __future__ import annotations

import argparse
import time
from dataclasses import fields

import numpy as np
from scipy import ndimage

from ebf.errors import EBFError, OptionError, ShapeError, SubsetError
from ebf.recognition.active import RecognitionData
from ebf.validation import as_finite_array, check_count, check_rng

__all__ = ["CLASS_NAMES", "render_image", "filter_bank", "descriptors_at", "generate", "load", "save"]

CLASS_NAMES = ("rings-disk", "bands-h/v", "bands-v/h", "blocks-check/dots", "blocks-dots/check",
               "quadrants", "bar", "diagonal", "hatch-disk", "frame")

# textures: (kind, orientation in degrees, frequency in cycles per pixel)
_TEX = {
    "rings": ("rings", 0, 0.09), "gratH": ("grating", 0, 0.14), "gratV": ("grating", 90, 0.14),
    "grat45": ("grating", 45, 0.07), "check": ("checker", 0, 0.06), "dots": ("dots", 0, 0.10),
    "hatch": ("hatch", 30, 0.12), "noise": ("noise", 0, 0.0), "fine": ("grating", 135, 0.25), "flat": ("flat", 0, 0.0),
}
# parts: (shape, dx, dy, width, height, texture) in pixels of a 128 image, relative to the object centre
_CLASSES = (
    [("ellipse", 0, 0, 70, 70, "rings")],
    [("rect", 0, -22, 90, 34, "gratH"), ("rect", 0, 22, 90, 34, "gratV")],
    [("rect", 0, -22, 90, 34, "gratV"), ("rect", 0, 22, 90, 34, "gratH")],
    [("rect", -24, 0, 40, 80, "check"), ("rect", 24, 0, 40, 80, "dots")],
    [("rect", -24, 0, 40, 80, "dots"), ("rect", 24, 0, 40, 80, "check")],
    [("rect", -20, -20, 38, 38, "hatch"), ("rect", 20, -20, 38, 38, "noise"),
     ("rect", -20, 20, 38, 38, "noise"), ("rect", 20, 20, 38, 38, "hatch")],
    [("rect", 0, 0, 30, 96, "grat45")],
    [("ellipse", -30, -30, 30, 30, "fine"), ("ellipse", 0, 0, 30, 30, "fine"), ("ellipse", 30, 30, 30, 30, "fine")],
    [("ellipse", 0, 0, 70, 70, "hatch")],
    [("frame", 0, 0, 96, 96, "grat45"), ("ellipse", 0, 0, 30, 30, "flat")],
)


def _texture(kind: str, theta: float, freq: float, X: np.ndarray, Y: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """A texture with values in [−1, 1] on the pixel grid X, Y."""
    phase = rng.uniform(0, 2 * np.pi)
    c, s = np.cos(np.radians(theta)), np.sin(np.radians(theta))
    u, v = X * c + Y * s, -X * s + Y * c
    if kind == "grating":
        return np.sin(2 * np.pi * freq * u + phase)
    if kind == "hatch":
        return 0.5 * (np.sin(2 * np.pi * freq * u + phase) + np.sin(2 * np.pi * freq * v + phase))
    if kind == "checker":
        return np.sign(np.sin(2 * np.pi * freq * u + phase) * np.sin(2 * np.pi * freq * v + phase)) * 0.8
    if kind == "dots":
        return np.clip(2.5 * np.cos(2 * np.pi * freq * u + phase) * np.cos(2 * np.pi * freq * v + phase) - 1.2, -1, 1)
    if kind == "rings":
        r = np.hypot(X - X.mean(), Y - Y.mean())
        return np.sin(2 * np.pi * freq * r + phase)
    if kind == "noise":
        n = ndimage.gaussian_filter(rng.standard_normal(X.shape), 2.0, truncate=3.0)
        return np.clip(n / (n.std() + 1e-12) * 0.6, -1, 1)
    if kind == "flat":
        return np.full(X.shape, rng.choice([-0.8, 0.8]))
    raise OptionError(f"unknown texture {kind!r}")


def _shape_mask(shape: str, X, Y, cx, cy, w, h) -> np.ndarray:
    """A soft (anti-aliased) mask of a part, 1 inside."""
    if shape == "ellipse":
        d = np.hypot((X - cx) / (w / 2), (Y - cy) / (h / 2))
        return np.clip((1 - d) * min(w, h) / 4, 0, 1)
    if shape == "rect":
        d = np.maximum(np.abs(X - cx) - w / 2, np.abs(Y - cy) - h / 2)
        return np.clip(-d / 2, 0, 1)
    if shape == "frame":
        outer = np.maximum(np.abs(X - cx) - w / 2, np.abs(Y - cy) - h / 2)
        inner = np.maximum(np.abs(X - cx) - w / 2 + 18, np.abs(Y - cy) - h / 2 + 18)
        return np.clip(-outer / 2, 0, 1) * np.clip(inner / 2, 0, 1)
    raise OptionError(f"unknown shape {shape!r}")


def render_image(label: int, rng: np.random.Generator, size: int = 128) -> np.ndarray:
    """One image of class ``label``, drawn with ``rng``.

    Parameters
    ----------
    label : int
        The class, 0..9 (:data:`CLASS_NAMES`).
    rng : numpy.random.Generator
        The source of randomness (object position, scale, textures, clutter, noise).
    size : int
        Side of the square image in pixels (≥ 16; the layouts are defined for 128 and scaled).

    Returns
    -------
    numpy.ndarray
        Float grey levels in [0, 1], shape (size, size).

    Raises
    ------
    SubsetError
        ``label`` out of range.
    EBFError
        ``size`` not an integer ≥ 16; ``rng`` not a Generator.
    """
    check_rng(rng)
    size = check_count(size, "size", 16)
    if isinstance(label, (bool, np.bool_)) or not isinstance(label, (int, np.integer)) or not 0 <= label < len(_CLASSES):
        raise SubsetError(f"label must be an integer in 0..{len(_CLASSES) - 1}, got {label!r}")
    k = size / 128.0
    Y, X = np.mgrid[0:size, 0:size].astype(float)
    # background: smooth noise at a random grey level
    bg = ndimage.gaussian_filter(rng.standard_normal((size, size)), 6 * k, truncate=3.0)
    img = 0.5 + rng.uniform(-0.15, 0.15) + 0.25 * bg / (bg.std() + 1e-12)
    # clutter: two distractor blobs with the texture of random other parts
    all_tex = list(_TEX)
    for _ in range(rng.integers(2, 5)):
        name = all_tex[rng.integers(len(all_tex))]
        kind, th, fr = _TEX[name]
        cx, cy = rng.uniform(0, size, 2)
        r = rng.uniform(10, 26) * k
        m = _shape_mask("ellipse", X, Y, cx, cy, 2 * r, 2 * r)
        img = img * (1 - m) + m * (0.5 + 0.35 * _texture(kind, th + rng.uniform(0, 180), fr / k, X, Y, rng))
    # the object
    cx0, cy0 = size / 2 + rng.uniform(-20, 20, 2) * k
    scale = rng.uniform(0.8, 1.2) * k
    contrast = rng.uniform(0.15, 0.45)
    for shape, dx, dy, w, h, tex in _CLASSES[label]:
        if len(_CLASSES[label]) > 1 and rng.random() < 0.15:
            continue  # a missing part
        kind, th, fr = _TEX[tex]
        m = _shape_mask(shape, X, Y, cx0 + dx * scale, cy0 + dy * scale, w * scale, h * scale)
        t = _texture(kind, th + rng.uniform(-20, 20), fr * rng.uniform(0.85, 1.15) / scale, X, Y, rng)
        img = img * (1 - m) + m * (0.5 + rng.uniform(-0.1, 0.1) + contrast * t)
    img = img + rng.normal(0, 0.08, img.shape)
    return np.clip(img, 0, 1)


def filter_bank(size: int, wavelengths: tuple[float, ...] = (4.0, 10.0), orientations: int = 4) -> np.ndarray:
    """Complex Gabor transfer functions (one per scale × orientation) on the FFT grid (Sect. 5.5.2).

    Parameters
    ----------
    size : int
        Side of the (square) images.
    wavelengths : sequence of float
        Wavelengths in pixels (> 2: below the Nyquist limit), one scale each.
    orientations : int
        Orientations per scale, evenly spaced over 180°.

    Returns
    -------
    numpy.ndarray
        Shape (len(wavelengths) · orientations, size, size), Gaussian bumps in frequency space.

    Raises
    ------
    EBFError
        Non-positive sizes or counts, wavelengths not finite or ≤ 2.
    """
    size = check_count(size, "size", 1)
    orientations = check_count(orientations, "orientations", 1)
    wl = np.asarray(wavelengths)
    if wl.dtype == bool or wl.dtype.kind not in "iuf" or wl.ndim != 1 or wl.size == 0:
        raise ShapeError(f"wavelengths must be a non-empty sequence of numbers, got {wavelengths!r}")
    if not np.all(np.isfinite(wl)) or (wl <= 2).any():
        raise EBFError(f"wavelengths must be finite and > 2 pixels (the Nyquist limit), got {wavelengths!r}")
    fy = np.fft.fftfreq(size)[:, None]
    fx = np.fft.fftfreq(size)[None, :]
    out = []
    for lam in wl.astype(float):
        f0 = 1.0 / lam
        sigma = 0.35 * f0  # octave-ish bandwidth
        for j in range(orientations):
            th = np.pi * j / orientations
            u0, v0 = f0 * np.cos(th), f0 * np.sin(th)
            out.append(np.exp(-((fx - u0) ** 2 + (fy - v0) ** 2) / (2 * sigma ** 2)))
    return np.array(out)


def _block_energies(images: np.ndarray, bank: np.ndarray, block: int) -> np.ndarray:
    """Mean filter energy |g * I|² of every filter and the mean intensity over ``block`` × ``block`` blocks.

    Shape (N, F + 1, H / block, W / block). The Gabor responses are computed by FFT in single precision.
    """
    from scipy import fft

    N, H, W = images.shape
    x = (images - images.mean(axis=(1, 2), keepdims=True)).astype(np.float32)
    r = fft.ifft2(fft.fft2(x)[:, None] * bank[None].astype(np.float32))  # (N, F, H, W) complex64
    energy = r.real ** 2 + r.imag ** 2
    chans = np.concatenate((energy, images[:, None].astype(np.float32)), axis=1)
    return chans.reshape(N, -1, H // block, block, W // block, block).mean(axis=(3, 5))


def descriptors_at(blocks: np.ndarray, positions: np.ndarray, patch: int = 32, cells: int = 2, block: int = 4) -> np.ndarray:
    """The gist-like descriptor of the patch centred at each position (row, col), for every image (Sect. 5.5.2).

    Parameters
    ----------
    blocks : array (N, F + 1, H / block, W / block)
        Block-averaged filter energies and intensity (the generator's block table).
    positions : int array (P, 2)
        Patch centres (row, col), multiples of ``block``, with the patch inside the image.
    patch : int
        Patch side in pixels.
    cells : int
        The patch is split into cells × cells cells; ``patch / cells`` must be a multiple of ``block``.
    block : int
        Side of a block in pixels.

    Returns
    -------
    numpy.ndarray
        Shape (N, P, (F + 1)·cells²): per cell the log-compressed mean energy of every filter and
        the mean intensity.

    Raises
    ------
    ShapeError
        ``blocks`` not a finite 4-d array, ``positions`` not (P, 2) integers.
    SubsetError
        Positions off the block grid or with the patch outside the image.
    """
    B = as_finite_array(blocks, "blocks", ndim=4)
    patch = check_count(patch, "patch", 1)
    cells = check_count(cells, "cells", 1)
    block = check_count(block, "block", 1)
    raw = np.asarray(positions)
    if raw.dtype == bool or raw.dtype.kind not in "iu" or raw.ndim != 2 or raw.shape[1] != 2:
        raise ShapeError(f"positions must be an integer array of shape (P, 2), got {raw.dtype} {raw.shape}")
    pos = raw.astype(np.int64)
    if (pos % block).any() or patch % cells or (patch // cells) % block or (patch // 2) % block:
        raise SubsetError(f"positions must be multiples of {block} and cells a multiple of {block} pixels")
    H, W = B.shape[2] * block, B.shape[3] * block
    if pos.size and ((pos - patch // 2).min() < 0 or (pos[:, 0] + patch // 2).max() > H or (pos[:, 1] + patch // 2).max() > W):
        raise SubsetError(f"every patch of side {patch} around the positions must lie inside the {H} × {W} image")
    blocks = B
    S = np.zeros(blocks.shape[:2] + (blocks.shape[2] + 1, blocks.shape[3] + 1))
    S[:, :, 1:, 1:] = blocks.cumsum(axis=2, dtype=np.float64).cumsum(axis=3)
    c = patch // cells // block
    top, left = (pos[:, 0] - patch // 2) // block, (pos[:, 1] - patch // 2) // block
    feats = []
    for i in range(cells):
        for j in range(cells):
            r0, c0 = top + i * c, left + j * c
            r1, c1 = r0 + c, c0 + c
            feats.append((S[:, :, r1, c1] - S[:, :, r0, c1] - S[:, :, r1, c0] + S[:, :, r0, c0]) / (c * c))
    d = np.concatenate(feats, axis=1).transpose(0, 2, 1)  # (N, P, (F + 1)·cells²)
    nF = blocks.shape[1] - 1
    is_energy = np.tile(np.arange(nF + 1) < nF, cells * cells)
    return np.where(is_energy, np.log1p(50 * np.maximum(d, 0)), d)


def _kmeans(data: np.ndarray, k: int, rng: np.random.Generator, iters: int = 25) -> np.ndarray:
    import warnings
    from scipy.cluster.vq import kmeans2
    init = data[rng.choice(data.shape[0], k, replace=False)]  # randomly initialized centroids (Sect. 5.5.2)
    with warnings.catch_warnings():
        # a cluster may lose all its points (tiny data sets); its centroid then stays where it was,
        # still a valid prototype (it just attracts nothing)
        warnings.filterwarnings("ignore", message="One of the clusters is empty")
        centroids, _ = kmeans2(data, init, iter=iters, minit="matrix", missing="warn")
    return centroids


def _nearest(data: np.ndarray, codebook: np.ndarray) -> np.ndarray:
    from scipy.cluster.vq import vq
    flat = data.reshape(-1, data.shape[-1])
    idx, _ = vq(flat, codebook, check_finite=False)
    return idx.reshape(data.shape[:-1])


def generate(images_per_class: int = 40, *, seed: int = 2014, size: int = 128, patch: int = 32, stride: int = 4,
             n_features: int = 100, n_actions: int = 50, codebook_samples: int = 20_000, kmeans_iter: int = 25,
             keep_images: bool = True, verbose: bool = False) -> RecognitionData:
    """Generate the data set (Sect. 5.5 stand-in); seeded and deterministic.

    The class-conditional statistics are fixed by the seed alone, not by ``images_per_class``
    (image i of class c is drawn from its own generator).

    Parameters
    ----------
    images_per_class : int
        Images of each of the 10 classes (1..1000; the thesis uses 100).
    seed : int
        Seed of everything (images, prototypes, codebook samples).
    size : int
        Image side in pixels (a multiple of ``stride``, larger than ``patch``).
    patch : int
        Patch side in pixels (32: the thesis' 64 of a 256 image).
    stride : int
        Spacing of the grid of candidate patch positions (and the block size of the descriptors).
    n_features : int
        |Θ_z|, the number of sensory prototypes (100 in the thesis).
    n_actions : int
        |Θ_u|, the number of action prototypes (50 in the thesis).
    codebook_samples : int
        Random positions / descriptors the two k-means runs use (20 000 in Sect. 5.5.2); at least
        ``max(n_features, n_actions)``.
    kmeans_iter : int
        Iterations of each k-means run.
    keep_images : bool
        Keep the images in the record.
    verbose : bool
        Print timings.

    Returns
    -------
    ebf.recognition.RecognitionData
        ``labels`` (N,), ``grid_positions`` (P, 2), ``grid_actions`` (P,) — the action prototype
        nearest to each grid position, ``grid_features`` (N, P) — the sensory prototype there,
        ``action_positions`` (A, 2), ``action_features`` (N, A), ``action_descriptors`` (N, A, D)
        (the NN baseline), ``codebook`` (Z, D), ``n_features`` = Z, ``class_names``, ``patch``,
        ``seed`` and the ``images`` (N, size, size) uint8 (if ``keep_images``).

    Raises
    ------
    EBFError
        Sizes or counts out of range (e.g. a patch that does not fit, more than 1000 images per class).
    """
    images_per_class = check_count(images_per_class, "images_per_class", 1)
    if images_per_class > 1000:
        raise EBFError(f"at most 1000 images per class (one random stream each), got {images_per_class}")
    seed = check_count(seed, "seed")
    stride = check_count(stride, "stride", 1)
    patch = check_count(patch, "patch", 2 * stride)
    size = check_count(size, "size", patch + stride)
    n_features = check_count(n_features, "n_features", 1)
    n_actions = check_count(n_actions, "n_actions", 1)
    codebook_samples = check_count(codebook_samples, "codebook_samples", max(n_features, n_actions))
    kmeans_iter = check_count(kmeans_iter, "kmeans_iter", 1)
    if size % stride or patch % (2 * stride):
        raise EBFError(f"size ({size}) must be a multiple of stride ({stride}) and patch ({patch}) of 2·stride")
    t0 = time.perf_counter()
    C = len(_CLASSES)
    labels = np.repeat(np.arange(C), images_per_class)
    ss = np.random.SeedSequence(seed)
    img_seeds, pos_seed, code_seed = ss.spawn(3)
    per_image = img_seeds.spawn(C * 1000)  # image i of class c uses stream c·1000 + i
    images = np.array([render_image(int(c), np.random.default_rng(per_image[int(c) * 1000 + i]), size)
                       for c in range(C) for i in range(images_per_class)])
    if verbose:
        print(f"rendered {images.shape[0]} images in {time.perf_counter() - t0:.1f} s")
    half = patch // 2
    lo, hi = half, size - half
    grid = np.array([(r, c) for r in range(lo, hi + 1, stride) for c in range(lo, hi + 1, stride)], dtype=np.int64)
    # action prototypes: k-means of random patch positions (Sect. 5.5.3)
    prng = np.random.default_rng(pos_seed)
    random_pos = prng.uniform(lo, hi, size=(codebook_samples, 2))
    # snapped to the grid of candidate positions (the descriptors live on it)
    actions = (np.rint(_kmeans(random_pos, n_actions, prng, kmeans_iter) / stride) * stride).astype(np.int64)
    actions = np.clip(actions, lo, hi)
    order = np.lexsort((actions[:, 1], actions[:, 0]))  # row-major order of the prototypes, for plotting
    actions = actions[order]
    if np.unique(actions, axis=0).shape[0] < n_actions:
        raise EBFError("two action prototypes snapped to the same grid position; use a smaller stride")
    grid_actions = np.argmin(((grid[:, None, :] - actions[None, :, :]) ** 2).sum(-1), axis=1)
    bank = filter_bank(size)
    grid_desc = []
    for lo_i in range(0, images.shape[0], 32):
        B = _block_energies(images[lo_i:lo_i + 32], bank, stride)
        grid_desc.append(descriptors_at(B, grid, patch, block=stride).astype(np.float32))
    grid_desc = np.concatenate(grid_desc)
    action_grid = np.array([np.flatnonzero((grid == a).all(axis=1))[0] for a in actions])
    action_desc = grid_desc[:, action_grid]
    if verbose:
        print(f"descriptors after {time.perf_counter() - t0:.1f} s")
    # sensory prototypes: k-means of descriptors of random patches (Sect. 5.5.2)
    crng = np.random.default_rng(code_seed)
    pick_img = crng.integers(0, images.shape[0], codebook_samples)
    pick_pos = crng.integers(0, grid.shape[0], codebook_samples)
    sample = grid_desc[pick_img, pick_pos].astype(np.float64)
    mu, sd = sample.mean(axis=0), sample.std(axis=0) + 1e-9  # whiten so every channel counts
    codebook = _kmeans((sample - mu) / sd, n_features, crng, kmeans_iter)
    grid_features = _nearest((grid_desc - mu) / sd, codebook).astype(np.int16)
    action_features = _nearest((action_desc - mu) / sd, codebook).astype(np.int16)
    if verbose:
        print(f"codebooks and quantization after {time.perf_counter() - t0:.1f} s")
    return RecognitionData(
        labels=labels, grid_features=grid_features, grid_actions=grid_actions.astype(np.int16),
        action_features=action_features, n_features=int(codebook.shape[0]), class_names=CLASS_NAMES,
        grid_positions=grid, action_positions=actions,
        action_descriptors=((action_desc - mu) / sd).astype(np.float32), codebook=codebook, patch=patch, seed=seed,
        images=np.round(images * 255).astype(np.uint8) if keep_images else None)


def save(dataset: RecognitionData, path: str) -> None:
    """Write a data set from :func:`generate` to a compressed .npz file.

    Parameters
    ----------
    dataset : ebf.recognition.RecognitionData
        The record to write (fields that are ``None`` are left out).
    path : str
        Output file name.

    Raises
    ------
    EBFError
        ``dataset`` is not a RecognitionData.
    """
    if not isinstance(dataset, RecognitionData):
        raise EBFError(f"save() writes a RecognitionData, got {type(dataset).__name__}")
    arrays = {f.name: getattr(dataset, f.name) for f in fields(RecognitionData) if getattr(dataset, f.name) is not None}
    arrays["class_names"] = np.array(dataset.class_names)
    np.savez_compressed(path, **arrays)


def load(path: str) -> RecognitionData:
    """Read a data set written by :func:`save` (or the CLI).

    Parameters
    ----------
    path : str
        A .npz file written by :func:`save`.

    Returns
    -------
    ebf.recognition.RecognitionData
        The validated record.

    Raises
    ------
    EBFError
        The file lacks a field of the record.
    """
    with np.load(path, allow_pickle=False) as f:
        raw = {k: f[k] for k in f.files}
    known = {f.name for f in fields(RecognitionData)}
    missing = {"labels", "grid_features", "grid_actions", "action_features", "n_features"} - raw.keys()
    if missing:
        raise EBFError(f"{path} is not a recognition data set: it lacks {sorted(missing)}")
    kw = {k: v for k, v in raw.items() if k in known}
    for k in ("n_features", "patch", "seed"):
        if k in kw:
            kw[k] = int(kw[k])
    kw["class_names"] = tuple(str(c) for c in kw.get("class_names", ()))
    return RecognitionData(**kw)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description="Generate the synthetic sensorimotor recognition data set (Sect. 5.5 stand-in)")
    ap.add_argument("--out", required=True, help="output .npz path")
    ap.add_argument("--images-per-class", type=int, default=40, help="40 is the quick set; the thesis uses 100 (80 train, 20 test)")
    ap.add_argument("--seed", type=int, default=2014)
    ap.add_argument("--size", type=int, default=128)
    ap.add_argument("--no-images", action="store_true", help="do not store the images themselves")
    ap.add_argument("--codebook-samples", type=int, default=20_000, help="descriptors/positions for k-means (Sect. 5.5.2: 20 000)")
    args = ap.parse_args(argv)
    ds = generate(args.images_per_class, seed=args.seed, size=args.size, keep_images=not args.no_images,
                  codebook_samples=args.codebook_samples, verbose=True)
    save(ds, args.out)
    print(f"wrote {args.out}: {ds.n_images} images, {ds.n_actions} actions, {ds.n_features} features")


if __name__ == "__main__":
    main()
