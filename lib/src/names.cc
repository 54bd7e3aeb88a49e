// Stable names of the error codes, for logs and host error messages. Kept in its own
// translation unit so that a firmware that never prints them does not link the strings.
#include "safepilco/blob_encoder.h"
#include "safepilco/blob_error.h"

namespace safepilco {

const char* to_string(BlobError value) {
  switch (value) {
    case BlobError::kOk: return "ok";
    case BlobError::kNullBuffer: return "null_buffer";
    case BlobError::kTruncated: return "truncated";
    case BlobError::kBadMagic: return "bad_magic";
    case BlobError::kUnsupportedVersion: return "unsupported_version";
    case BlobError::kBadHeaderSize: return "bad_header_size";
    case BlobError::kBadTotalSize: return "bad_total_size";
    case BlobError::kBadSectionSize: return "bad_section_size";
    case BlobError::kCrcMismatch: return "crc_mismatch";
    case BlobError::kReservedNonZero: return "reserved_non_zero";
    case BlobError::kUnknownPolicyKind: return "unknown_policy_kind";
    case BlobError::kBadDims: return "bad_dims";
    case BlobError::kDimsTooLarge: return "dims_too_large";
    case BlobError::kNonFinite: return "non_finite";
    case BlobError::kNonPositive: return "non_positive";
    case BlobError::kValueOutOfRange: return "value_out_of_range";
    case BlobError::kBoundsNotOrdered: return "bounds_not_ordered";
    case BlobError::kFallbackOutsideBounds: return "fallback_outside_bounds";
    case BlobError::kUnknownFallbackKind: return "unknown_fallback_kind";
    case BlobError::kTooManyClauses: return "too_many_clauses";
    case BlobError::kBadLiteralCount: return "bad_literal_count";
    case BlobError::kLiteralDimOutOfRange: return "literal_dim_out_of_range";
    case BlobError::kUnknownRelation: return "unknown_relation";
    case BlobError::kBadString: return "bad_string";
    case BlobError::kRiskOutOfRange: return "risk_out_of_range";
    case BlobError::kRiskAboveThreshold: return "risk_above_threshold";
    case BlobError::kContentIdMismatch: return "content_id_mismatch";
    case BlobError::kDimsMismatch: return "dims_mismatch";
    case BlobError::kBoundsOutsideHardware: return "bounds_outside_hardware";
    case BlobError::kForcedExportRefused: return "forced_export_refused";
    case BlobError::kModelDimsMismatch: return "model_dims_mismatch";
  }
  return "unknown";
}

const char* to_string(BlobField value) {
  switch (value) {
    case BlobField::kNone: return "none";
    case BlobField::kMagic: return "magic";
    case BlobField::kVersion: return "version";
    case BlobField::kTotalSize: return "total_size";
    case BlobField::kHeaderSize: return "header_size";
    case BlobField::kPolicySize: return "policy_size";
    case BlobField::kGateSize: return "gate_size";
    case BlobField::kMetadataSize: return "metadata_size";
    case BlobField::kHeaderReserved: return "header_reserved";
    case BlobField::kCrc: return "crc";
    case BlobField::kPolicyKind: return "policy_kind";
    case BlobField::kStateDim: return "state_dim";
    case BlobField::kActionDim: return "action_dim";
    case BlobField::kBasisCount: return "basis_count";
    case BlobField::kPolicyReserved: return "policy_reserved";
    case BlobField::kInputMean: return "input_mean";
    case BlobField::kInputScale: return "input_scale";
    case BlobField::kAmplitude: return "amplitude";
    case BlobField::kLinearWeights: return "linear_weights";
    case BlobField::kLinearBias: return "linear_bias";
    case BlobField::kRbfCentres: return "rbf_centres";
    case BlobField::kRbfLengthscales: return "rbf_lengthscales";
    case BlobField::kRbfWeights: return "rbf_weights";
    case BlobField::kFallbackKind: return "fallback_kind";
    case BlobField::kGateFlags: return "gate_flags";
    case BlobField::kClauseCount: return "clause_count";
    case BlobField::kGateReserved: return "gate_reserved";
    case BlobField::kActionLo: return "action_lo";
    case BlobField::kActionHi: return "action_hi";
    case BlobField::kSlewLimit: return "slew_limit";
    case BlobField::kFallbackAction: return "fallback_action";
    case BlobField::kClauseReserved: return "clause_reserved";
    case BlobField::kLiteralCount: return "literal_count";
    case BlobField::kLiteralDim: return "literal_dim";
    case BlobField::kLiteralRelation: return "literal_relation";
    case BlobField::kLiteralReserved: return "literal_reserved";
    case BlobField::kLiteralLo: return "literal_lo";
    case BlobField::kLiteralHi: return "literal_hi";
    case BlobField::kTaskName: return "task_name";
    case BlobField::kTrainerVersion: return "trainer_version";
    case BlobField::kPredictedRisk: return "predicted_risk";
    case BlobField::kRiskThreshold: return "risk_threshold";
    case BlobField::kMetadataFlags: return "metadata_flags";
    case BlobField::kMetadataReserved: return "metadata_reserved";
    case BlobField::kContentId: return "content_id";
    case BlobField::kModelSize: return "model_size";
    case BlobField::kModelInputDim: return "model_input_dim";
    case BlobField::kModelOutputDim: return "model_output_dim";
    case BlobField::kModelPointCount: return "model_point_count";
    case BlobField::kModelReserved: return "model_reserved";
    case BlobField::kModelInputMean: return "model_input_mean";
    case BlobField::kModelInputScale: return "model_input_scale";
    case BlobField::kModelTargetMean: return "model_target_mean";
    case BlobField::kModelTargetScale: return "model_target_scale";
    case BlobField::kModelInducing: return "model_inducing";
    case BlobField::kModelLengthscales: return "model_lengthscales";
    case BlobField::kModelSignalVariance: return "model_signal_variance";
    case BlobField::kModelNoiseVariance: return "model_noise_variance";
    case BlobField::kModelBeta: return "model_beta";
    case BlobField::kModelVarianceFactor: return "model_variance_factor";
  }
  return "unknown";
}

const char* to_string(EncodeError value) {
  switch (value) {
    case EncodeError::kOk: return "ok";
    case EncodeError::kMissingArray: return "missing_array";
    case EncodeError::kBadDims: return "bad_dims";
    case EncodeError::kStringTooLong: return "string_too_long";
    case EncodeError::kBufferTooSmall: return "buffer_too_small";
    case EncodeError::kInvalidContents: return "invalid_contents";
  }
  return "unknown";
}

}  // namespace safepilco
