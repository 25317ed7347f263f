"""Input images through OpenImageIO: formats, bit depths, grey, alpha, EXIF orientation, errors; atomic writers."""
import numpy as np
import OpenImageIO as oiio
import pytest
from skimage import data

from animallift.errors import InputError
from animallift.imaging import (BACKGROUND, atomic_output, file_digest, load_image, srgb_decode, srgb_encode,
                                write_exr, write_png)

CAT = data.chelsea()  # uint8 [300, 451, 3]
CAT_F = CAT.astype(np.float32) / 255.0


def _raw_write(path, pixels, type_desc, **attrs):
    """Write with OIIO directly (independent of the writers under test)."""
    h, w = pixels.shape[:2]
    c = 1 if pixels.ndim == 2 else pixels.shape[2]
    spec = oiio.ImageSpec(w, h, c, type_desc)
    for k, v in attrs.items():
        spec.attribute(k, v)
    out = oiio.ImageOutput.create(str(path))
    assert out.open(str(path), spec), oiio.geterror()
    assert out.write_image(np.ascontiguousarray(pixels.reshape(h, w, c)))
    out.close()
    return path


@pytest.mark.parametrize("ext, tol", [("png", 0.5 / 255), ("tif", 0.5 / 255), ("jpg", 0.06), ("webp", 0.08)])
def test_8bit_formats_load_as_display_referred_rgb(tmp_path, ext, tol):
    path = _raw_write(tmp_path / f"cat.{ext}", CAT, oiio.UINT8)
    img = load_image(path)
    assert img.rgb.shape == (300, 451, 3) and img.rgb.dtype == np.float32 and img.mask is None
    assert 0.0 <= img.rgb.min() and img.rgb.max() <= 1.0
    assert np.abs(img.rgb - CAT_F).mean() < tol
    assert img.digest == file_digest(path) and img.path == path and img.orientation == 1


@pytest.mark.parametrize("ext", ["png", "tif"])
def test_16bit(tmp_path, ext):
    path = _raw_write(tmp_path / f"cat16.{ext}", (CAT.astype(np.uint16) * 257), oiio.UINT16)
    assert np.abs(load_image(path).rgb - CAT_F).max() < 1e-4


def test_linear_exr_is_converted_to_srgb(tmp_path):
    path = _raw_write(tmp_path / "cat.exr", srgb_decode(CAT_F), oiio.FLOAT)
    img = load_image(path)
    assert img.file_format == "openexr"
    assert np.abs(img.rgb - CAT_F).max() < 1e-4   # linear → display-referred, not shown as dark linear values


def test_exr_tagged_srgb_is_taken_as_is(tmp_path):
    # the colour-space tag wins over the "EXR is linear" convention
    path = _raw_write(tmp_path / "cat_srgb.exr", CAT_F, oiio.FLOAT, **{"oiio:ColorSpace": "srgb_rec709_scene"})
    assert np.abs(load_image(path).rgb - CAT_F).max() < 1e-6


def test_grey_becomes_rgb(tmp_path):
    grey = (CAT.mean(axis=2)).astype(np.uint8)
    img = load_image(_raw_write(tmp_path / "grey.png", grey, oiio.UINT8))
    assert img.rgb.shape == (300, 451, 3)
    assert np.array_equal(img.rgb[..., 0], img.rgb[..., 2]) and np.allclose(img.rgb[..., 1], grey / 255.0, atol=1e-6)


def _disk_alpha():
    yy, xx = np.mgrid[0:300, 0:451]
    return (((yy - 150) ** 2 + (xx - 225) ** 2) < 100 ** 2).astype(np.uint8) * 255


def test_rgba_alpha_becomes_the_mask_and_is_composited(tmp_path):
    rgba = np.dstack([CAT, _disk_alpha()])
    path = write_png(tmp_path / "cat_rgba.png", rgba)   # unassociated, as PNG stores it
    img = load_image(path)
    assert img.mask is not None and img.mask.shape == (300, 451)
    inside, outside = img.mask > 0.5, img.mask < 0.5
    assert np.array_equal(inside, _disk_alpha() > 0)
    assert np.allclose(img.rgb[outside], BACKGROUND, atol=1e-6)           # transparent → neutral grey
    assert np.abs(img.rgb[inside] - CAT_F[inside]).max() < 1e-6           # opaque → the photo itself


def test_rgba_exr_composites_in_linear(tmp_path):
    a = (_disk_alpha() / 255.0).astype(np.float32)
    lin = srgb_decode(CAT_F) * a[..., None]                                # EXR: associated alpha
    img = load_image(_raw_write(tmp_path / "cat_rgba.exr", np.dstack([lin, a]), oiio.FLOAT))
    assert np.allclose(img.mask, a)
    assert np.allclose(img.rgb[a == 0], BACKGROUND, atol=1e-4)
    assert np.abs(img.rgb[a == 1] - CAT_F[a == 1]).max() < 1e-4


@pytest.mark.parametrize("orientation, undo", [(3, lambda x: np.rot90(x, 2)), (6, lambda x: np.rot90(x, -1)),
                                               (8, lambda x: np.rot90(x, 1)), (2, lambda x: x[:, ::-1])])
def test_exif_orientation_is_honoured(tmp_path, orientation, undo):
    # store the pixels so that applying the EXIF transform yields the upright cat
    stored = {3: np.rot90(CAT, 2), 6: np.rot90(CAT, 1), 8: np.rot90(CAT, -1), 2: CAT[:, ::-1]}[orientation]
    assert np.array_equal(undo(stored), CAT)
    path = _raw_write(tmp_path / f"rot{orientation}.jpg", stored, oiio.UINT8, Orientation=orientation)
    img = load_image(path)
    assert img.orientation == orientation and img.rgb.shape == (300, 451, 3)
    assert np.abs(img.rgb - CAT_F).mean() < 0.06


def test_missing_unreadable_and_unsupported_files(tmp_path):
    with pytest.raises(InputError, match="does not exist"):
        load_image(tmp_path / "nope.png")
    junk = tmp_path / "junk.jpg"
    junk.write_bytes(b"this is not a jpeg at all")
    with pytest.raises(InputError, match=r"cannot read image '.*junk\.jpg'.*use a JPEG, PNG, TIFF, EXR or WebP"):
        load_image(junk)
    bmp = _raw_write(tmp_path / "cat.bmp", CAT, oiio.UINT8)
    with pytest.raises(InputError, match=r"cat\.bmp' is bmp, which is not supported"):
        load_image(bmp)


@pytest.mark.parametrize("channels", [1, 2, 3, 4])
@pytest.mark.parametrize("dtype", [np.uint8, np.uint16, np.float32])
def test_write_png_roundtrip(tmp_path, channels, dtype):
    rng = np.random.default_rng(channels)
    a = rng.random((7, 9, channels)).astype(np.float32)
    if dtype != np.float32:
        a = (a * np.iinfo(dtype).max).round().astype(dtype)
    path = write_png(tmp_path / "x.png", a[..., 0] if channels == 1 else a)
    inp = oiio.ImageInput.open(str(path), _unassoc_config())
    back = inp.read_image(oiio.UNKNOWN)
    inp.close()
    assert back.dtype == (np.uint16 if dtype == np.uint16 else np.uint8)
    want = a if dtype != np.float32 else np.round(a * 255).astype(np.uint8)
    assert np.array_equal(back.reshape(7, 9, channels), want)


def _unassoc_config():
    cfg = oiio.ImageSpec()
    cfg.attribute("oiio:UnassociatedAlpha", 1)
    return cfg


def test_write_png_float_16bit_and_exr(tmp_path):
    a = np.random.default_rng(0).random((5, 6, 3)).astype(np.float32)
    back = load_image(write_png(tmp_path / "f16.png", a, bits=16), photo=False).rgb
    assert np.abs(back - a).max() < 1e-4
    depth = np.full((4, 5), np.inf, np.float32)
    depth[1:3, 1:4] = 2.5
    path = write_exr(tmp_path / "depth.exr", depth)
    got = oiio.ImageBuf(str(path)).get_pixels(oiio.FLOAT)[..., 0]
    assert np.array_equal(got, depth)
    half = write_exr(tmp_path / "h.exr", a, half=True)
    assert oiio.ImageBuf(str(half)).spec().format == oiio.HALF
    with pytest.raises(ValueError):
        write_png(tmp_path / "bad.png", np.zeros((2, 2, 5)))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["depth.exr", "f16.png", "h.exr"]


def test_atomic_output_leaves_old_file_on_failure(tmp_path):
    target = tmp_path / "t.png"
    write_png(target, np.zeros((2, 2), np.uint8))
    before = target.read_bytes()
    with pytest.raises(RuntimeError):
        with atomic_output(target) as tmp:
            tmp.write_bytes(b"partial")
            raise RuntimeError("crash mid-write")
    assert target.read_bytes() == before and [p.name for p in tmp_path.iterdir()] == ["t.png"]


def test_srgb_roundtrip():
    x = np.linspace(0, 1, 101, dtype=np.float32)
    assert np.allclose(srgb_encode(srgb_decode(x)), x, atol=1e-6)


def test_write_png_refuses_ambiguous_integer_dtypes(tmp_path):
    with pytest.raises(ValueError, match="uint8, uint16, bool or float"):
        write_png(tmp_path / "x.png", np.zeros((2, 2), np.int64))
    mask = np.array([[True, False]])
    path = write_png(tmp_path / "m.png", mask)
    assert np.array_equal(oiio.ImageBuf(str(path)).get_pixels(oiio.UINT8)[..., 0], [[255, 0]])
    assert not list(tmp_path.glob(".*"))
