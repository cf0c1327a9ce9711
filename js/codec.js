// The one codec between the kernel and the widgets (mirror of sfwidgets/widgets/serialize.py).
// An array travels as {dtype, shape, buffer}; buffer is a DataView / ArrayBuffer / typed array
// (in trait state) or an index into a message's buffer list (in custom messages). Bytes are
// little-endian, C order; float64 stays bit-exact.

const TYPES = {
  float64: Float64Array,
  float32: Float32Array,
  int32: Int32Array,
  uint32: Uint32Array,
  int16: Int16Array,
  uint16: Uint16Array,
  int8: Int8Array,
  uint8: Uint8Array,
};

const LITTLE = new Uint8Array(new Uint16Array([1]).buffer)[0] === 1;

function bytesOf(buf, buffers) {
  if (typeof buf === "number") {
    if (!buffers || buf < 0 || buf >= buffers.length) {
      throw new Error(`codec: buffer index ${buf} is not among the ${buffers ? buffers.length : 0} message buffers`);
    }
    buf = buffers[buf];
  }
  if (buf instanceof ArrayBuffer) return { ab: buf, off: 0, len: buf.byteLength };
  if (ArrayBuffer.isView(buf)) return { ab: buf.buffer, off: buf.byteOffset, len: buf.byteLength };
  throw new Error(`codec: expected binary data, got ${Object.prototype.toString.call(buf)}`);
}

/** {dtype, shape, buffer} -> {dtype, shape, data: TypedArray}; null stays null. */
export function decode(obj, buffers) {
  if (obj === null || obj === undefined) return null;
  const T = TYPES[obj.dtype];
  if (!T) throw new Error(`codec: unknown dtype ${JSON.stringify(obj.dtype)}`);
  const shape = Array.from(obj.shape || []);
  const n = shape.reduce((a, b) => a * b, 1);
  const { ab, off, len } = bytesOf(obj.buffer, buffers);
  if (len !== n * T.BYTES_PER_ELEMENT) {
    throw new Error(`codec: ${obj.dtype} array of shape [${shape}] needs ${n * T.BYTES_PER_ELEMENT} bytes, got ${len}`);
  }
  // Typed arrays use the host's byte order; every browser Jupyter runs in is little-endian.
  if (!LITTLE) throw new Error("codec: big-endian hosts are not supported");
  // A typed-array view needs an offset aligned to its element size; copy otherwise.
  const data = off % T.BYTES_PER_ELEMENT === 0 ? new T(ab, off, n) : new T(ab.slice(off, off + len));
  return { dtype: obj.dtype, shape, data };
}

/** Decode only the data (a typed array), or null. */
export function decodeData(obj, buffers) {
  const d = decode(obj, buffers);
  return d ? d.data : null;
}

/** A typed array -> {dtype, shape, buffer} for model.set (the buffer is owned, not a slice). */
export function encode(typed, shape) {
  const entry = Object.entries(TYPES).find(([, T]) => typed instanceof T);
  if (!entry) throw new Error("codec: encode needs a typed array of a supported dtype");
  const [dtype, T] = entry;
  // ipywidgets sends a view's whole underlying buffer, so give it an array that owns its own.
  const own = typed.byteOffset === 0 && typed.byteLength === typed.buffer.byteLength ? typed : new T(typed);
  return { dtype, shape: shape ? Array.from(shape) : [typed.length], buffer: own };
}

export const DTYPES = Object.keys(TYPES);
