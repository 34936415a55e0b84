// SPDX-License-Identifier: Apache-2.0
// Duet's exact text of a decoded value (duet::mw::dump): doubles as 64-bit hex patterns, integers and booleans as
// decimal, strings JSON-escaped as Duet escapes them — so a C++ test compares what a JavaScript decoder saw with the
// values it published. Shared by verify_mcap.mjs and view_client.mjs.
export const hex64 = (x) => {
  const dv = new DataView(new ArrayBuffer(8));
  dv.setFloat64(0, x, true);
  return dv.getBigUint64(0, true).toString(16).padStart(16, "0");
};
export const jsonString = (s) => {
  let out = '"';
  for (const ch of s) {
    const c = ch.codePointAt(0);
    if (ch === '"') out += '\\"';
    else if (ch === "\\") out += "\\\\";
    else if (ch === "\n") out += "\\n";
    else if (ch === "\t") out += "\\t";
    else if (ch === "\r") out += "\\r";
    else if (c < 0x20) out += "\\u" + c.toString(16).padStart(4, "0");
    else out += ch;
  }
  return out + '"';
};

// Duet's dump of a value of IDL type `type` (a primitive name or a struct name in `defs`).
export function dump(value, type, defs) {
  switch (type) {
    case "float64": case "double": return hex64(value);
    case "bool": case "boolean": return value ? "1" : "0";
    case "string": return jsonString(value);
    case "int8": case "uint8": case "int16": case "uint16": case "int32": case "uint32": case "int64": case "uint64":
      return BigInt(value).toString();
  }
  const def = defs.get(type);
  if (!def) throw new Error(`unknown type ${type}`);
  let out = "{";
  for (const f of def.definitions) {
    if (f.isConstant) continue;
    const v = value[f.name];
    out += f.name + "=";
    if (f.isArray) {
      out += "[";
      for (const e of v) out += dump(e, f.type, defs) + " ";
      out += "]";
    } else {
      out += dump(v, f.type, defs);
    }
    out += " ";
  }
  return out + "}";
}

