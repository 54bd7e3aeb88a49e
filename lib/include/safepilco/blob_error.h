// Why a blob was refused: one error code per failure class, plus which field and which element,
// so that a log line (or the host exporter's error message) names the exact problem.
#ifndef SAFEPILCO_BLOB_ERROR_H_
#define SAFEPILCO_BLOB_ERROR_H_

#include <cstdint>

namespace safepilco {

enum class BlobError : std::uint8_t {
  kOk = 0,
  kNullBuffer,  // data == nullptr
  kTruncated,   // buffer shorter than the header, or than total_size
  kBadMagic,
  kUnsupportedVersion,  // major not 1 or 2, or minor newer than this loader
  kBadHeaderSize,
  kBadTotalSize,    // total_size != sum of the parts, or above kMaxTotalSize
  kBadSectionSize,  // a section size disagrees with what its content implies
  kCrcMismatch,
  kReservedNonZero,  // a reserved byte, unknown flag bit or unused field is not 0
  kUnknownPolicyKind,
  kBadDims,           // zero state/action dim, basis count 0 for rbf or != 0 for linear
  kDimsTooLarge,      // above the compile-time capacity (config.h)
  kNonFinite,         // NaN or Inf
  kNonPositive,       // input_scale, amplitude, lengthscale or slew limit <= 0
  kValueOutOfRange,   // policy value with |v| > 1e9, or scale / amplitude / lengthscale < 1e-9
  kBoundsNotOrdered,  // action_lo > action_hi, literal lo > hi
  kFallbackOutsideBounds,
  kUnknownFallbackKind,
  kTooManyClauses,
  kBadLiteralCount,  // 0 or above kMaxLiteralsPerClause
  kLiteralDimOutOfRange,
  kUnknownRelation,
  kBadString,           // task name / trainer version: not NUL-terminated printable ASCII
  kRiskOutOfRange,      // predicted risk or threshold outside [0, 1]
  kRiskAboveThreshold,  // risk > threshold but the export is not marked forced
  kContentIdMismatch,
  // Refused by the Controller when installing an otherwise valid blob:
  kDimsMismatch,           // blob dims differ from the firmware's plant
  kBoundsOutsideHardware,  // the blob's action bounds do not intersect the hardware bounds
  kForcedExportRefused,    // forced export and the firmware does not accept those
  // Blob v2 model section (appended: the values above keep their numbers):
  kModelDimsMismatch,  // model inputs != D + U or outputs != D
};

// Which part of the blob an error refers to.
enum class BlobField : std::uint8_t {
  kNone = 0,
  kMagic,
  kVersion,
  kTotalSize,
  kHeaderSize,
  kPolicySize,
  kGateSize,
  kMetadataSize,
  kHeaderReserved,
  kCrc,
  kPolicyKind,
  kStateDim,
  kActionDim,
  kBasisCount,
  kPolicyReserved,
  kInputMean,
  kInputScale,
  kAmplitude,
  kLinearWeights,
  kLinearBias,
  kRbfCentres,
  kRbfLengthscales,
  kRbfWeights,
  kFallbackKind,
  kGateFlags,
  kClauseCount,
  kGateReserved,
  kActionLo,
  kActionHi,
  kSlewLimit,
  kFallbackAction,
  kClauseReserved,
  kLiteralCount,
  kLiteralDim,
  kLiteralRelation,
  kLiteralReserved,
  kLiteralLo,
  kLiteralHi,
  kTaskName,
  kTrainerVersion,
  kPredictedRisk,
  kRiskThreshold,
  kMetadataFlags,
  kMetadataReserved,
  kContentId,
  // Blob v2 model section (appended):
  kModelSize,
  kModelInputDim,
  kModelOutputDim,
  kModelPointCount,
  kModelReserved,
  kModelInputMean,
  kModelInputScale,
  kModelTargetMean,
  kModelTargetScale,
  kModelInducing,
  kModelLengthscales,
  kModelSignalVariance,
  kModelNoiseVariance,
  kModelBeta,
  kModelVarianceFactor,
};

struct LoadResult {
  BlobError error = BlobError::kOk;
  BlobField field = BlobField::kNone;
  std::uint16_t index = 0;   // element index in the field (row-major); literals: clause << 8 | literal
  std::uint32_t offset = 0;  // byte offset of the offending byte or value in the blob

  constexpr bool ok() const { return error == BlobError::kOk; }
};

// Short stable names for logs and host error messages ("crc_mismatch", "rbf_lengthscales").
const char* to_string(BlobError error);
const char* to_string(BlobField field);

}  // namespace safepilco

#endif  // SAFEPILCO_BLOB_ERROR_H_
