/*
 * Fake OpenHaptics HD API for building and testing adapters/openhaptics WITHOUT the
 * proprietary SDK. It declares only what ph15_openhaptics.c uses, with the signatures and
 * parameter/error codes of the HD API (OpenHaptics 3.x hdDefines.h, hdDevice.h,
 * hdScheduler.h as documented), so the adapter compiles unchanged against the real
 * <HD/hd.h>. Written for this project; contains no SensAble/3D Systems code.
 * The implementation (hd_fake.c) records every call; hd_fake.h is its test-side control.
 */
#ifndef PH15_FAKE_HD_HD_H
#define PH15_FAKE_HD_HD_H

#ifdef __cplusplus
extern "C" {
#endif

#define PH15_FAKE_OPENHAPTICS 1 /* lets tests tell the fake from the SDK */

/* calling conventions: empty outside Windows, as in the SDK */
#define HDAPI
#define HDAPIENTRY
#define HDCALLBACK

typedef unsigned int HDuint;
typedef unsigned char HDboolean;
typedef unsigned long HDulong;
typedef unsigned short HDushort;
typedef int HDint;
typedef double HDdouble;
typedef unsigned int HDerror;
typedef unsigned int HDenum;
typedef unsigned int HHD;

typedef struct {
    HDerror errorCode;     /* HD_* error code below */
    int internalErrorCode; /* device-specific code */
    HHD hHD;               /* device current when the error occurred */
} HDErrorInfo;

#define HD_DEVICE_ERROR(X) (((X).errorCode) != HD_SUCCESS)
#define HD_INVALID_HANDLE 0xFFFFFFFF

/* error codes (a subset) */
#define HD_SUCCESS 0x0000
#define HD_INVALID_ENUM 0x0100
#define HD_INVALID_VALUE 0x0101
#define HD_INVALID_OPERATION 0x0102
#define HD_WARM_MOTORS 0x0200
#define HD_EXCEEDED_MAX_FORCE 0x0201
#define HD_EXCEEDED_MAX_FORCE_IMPULSE 0x0202
#define HD_EXCEEDED_MAX_VELOCITY 0x0203
#define HD_FORCE_ERROR 0x0204
#define HD_DEVICE_FAULT 0x0300
#define HD_DEVICE_ALREADY_INITIATED 0x0301
#define HD_COMM_ERROR 0x0302
#define HD_COMM_CONFIG_ERROR 0x0303
#define HD_TIMER_ERROR 0x0304
#define HD_ILLEGAL_BEGIN 0x0400
#define HD_ILLEGAL_END 0x0401
#define HD_FRAME_ERROR 0x0402
#define HD_INVALID_PRIORITY 0x0500
#define HD_SCHEDULER_FULL 0x0501

/* parameters (a subset) */
#define HD_CURRENT_JOINT_ANGLES 0x2100      /* get: 3 doubles [rad] */
#define HD_INSTANTANEOUS_UPDATE_RATE 0x2601 /* get: servo rate [Hz] */
#define HD_CURRENT_JOINT_TORQUE 0x2703      /* set: 3 doubles [mN m] */

/* scheduler callbacks */
typedef unsigned int HDCallbackCode;
#define HD_CALLBACK_DONE 0
#define HD_CALLBACK_CONTINUE 1
typedef HDCallbackCode(HDCALLBACK *HDSchedulerCallback)(void *pUserData);

HDAPI HHD HDAPIENTRY hdGetCurrentDevice(void);
HDAPI void HDAPIENTRY hdBeginFrame(HHD hHD);
HDAPI void HDAPIENTRY hdEndFrame(HHD hHD);
HDAPI HDErrorInfo HDAPIENTRY hdGetError(void);
HDAPI void HDAPIENTRY hdGetDoublev(HDenum pname, HDdouble *params);
HDAPI void HDAPIENTRY hdSetDoublev(HDenum pname, const HDdouble *params);
/* calibration (hdDefines.h): hdCheckCalibration() returns one of these */
#define HD_CALIBRATION_OK 0x5000
#define HD_CALIBRATION_NEEDS_UPDATE 0x5001
#define HD_CALIBRATION_NEEDS_MANUAL_INPUT 0x5002
HDAPI HDenum HDAPIENTRY hdCheckCalibration(void);

/* "time in seconds since the start of the frame" (hdScheduler.h): NOT a clock */
HDAPI HDdouble HDAPIENTRY hdGetSchedulerTimeStamp(void);

#ifdef __cplusplus
}
#endif

#endif /* PH15_FAKE_HD_HD_H */
