/*
 * A stand-in for Kinova's communication-layer library (Kinova.API.CommLayerUbuntu.so and
 * Kinova.API.EthCommLayerUbuntu.so), for tests only. It exports the RS-485 pass-through symbols with
 * the same C signatures and forwards the 20-byte messages over a Unix SOCK_SEQPACKET socket to a fake
 * arm in another process (src/jaco_teach/kinova/fake_arm_server.py), so that the real ctypes link code
 * runs through a real C ABI.
 *
 * ABI note: Kinova declares the counters as C++ references (int &sent, int &received) and the Ethernet
 * configuration as EthernetCommConfig &config. A reference is passed as a pointer at the ABI level, so
 * this C file declares them as int* and EthernetCommConfig*; a caller built against Kinova's header and
 * this library interoperate.
 *
 * Wire to the fake arm: each OpenRS485_Write call is ONE datagram of quantity * 20 bytes (one "USB
 * packet"); each reply from the arm is one datagram of 20 bytes.
 *
 * Environment:
 *   KINOVA_STUB_SOCKET  path of the fake arm's data socket (no socket there -> 1015, as with no arm)
 *   KINOVA_STUB_MODE    "ok" (default) | "no_device" (init returns 1015) | "refuse_activation"
 *                       (OpenRS485_Activate returns 1021)
 *
 * Build: gcc -shared -fPIC -O2 -Wall -o libkinova_stub.so kinova_stub.c
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#define NO_ERROR_KINOVA 1
#define ERROR_JACO_CONNECTION 1007
#define ERROR_NOT_INITIALIZED 1010
#define ERROR_SENDPACKET_UNKNOWN 1014
#define ERROR_NO_DEVICE_FOUND 1015
#define ERROR_OPERATION_INCOMPLETED 1016
#define ERROR_FUNCTION_NOT_ACCESSIBLE 1021
#define RS485_MESSAGE_MAX_COUNT 3

typedef struct {
    short Command;
    unsigned char SourceAddress;
    unsigned char DestinationAddress;
    union {
        unsigned char DataByte[16];
        float DataFloat[4];
        unsigned int DataLong[4];
        unsigned short DataShort[8];
    };
} RS485_Message;

typedef struct {
    unsigned long localIpAddress;
    unsigned long subnetMask;
    unsigned long robotIpAddress;
    unsigned short localCmdport;
    unsigned short localBcastPort;
    unsigned short robotPort;
    unsigned long rxTimeOutInMs;
} EthernetCommConfig;

_Static_assert(sizeof(RS485_Message) == 20, "RS485_Message must be 20 bytes");

static int g_fd = -1;
static int g_active = 0;
static EthernetCommConfig g_eth;
static int g_eth_seen = 0;

static const char *mode(void) {
    const char *m = getenv("KINOVA_STUB_MODE");
    return m ? m : "ok";
}

static int stub_connect(void) {
    if (strcmp(mode(), "no_device") == 0) return ERROR_NO_DEVICE_FOUND;
    const char *path = getenv("KINOVA_STUB_SOCKET");
    if (!path || strlen(path) >= sizeof(((struct sockaddr_un *)0)->sun_path)) return ERROR_NO_DEVICE_FOUND;
    if (g_fd >= 0) { close(g_fd); g_fd = -1; }
    int fd = socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
    if (fd < 0) return ERROR_NO_DEVICE_FOUND;
    struct sockaddr_un addr;
    memset(&addr, 0, sizeof addr);
    addr.sun_family = AF_UNIX;
    strcpy(addr.sun_path, path);
    if (connect(fd, (struct sockaddr *)&addr, sizeof addr) != 0) {
        close(fd);
        return ERROR_NO_DEVICE_FOUND;
    }
    g_fd = fd;
    g_active = 0;
    return NO_ERROR_KINOVA;
}

static int rs485_activate(void) {
    if (g_fd < 0) return ERROR_NOT_INITIALIZED;
    if (strcmp(mode(), "refuse_activation") == 0) return ERROR_FUNCTION_NOT_ACCESSIBLE;
    g_active = 1;
    return NO_ERROR_KINOVA;
}

static int rs485_write(RS485_Message *msgs, int quantity, int *sent) {
    *sent = 0;
    if (g_fd < 0 || !g_active) return ERROR_NOT_INITIALIZED;
    /* the real library moves at most 3 messages per USB packet; a caller asking for more is wrong */
    if (quantity < 1 || quantity > RS485_MESSAGE_MAX_COUNT) return ERROR_OPERATION_INCOMPLETED;
    ssize_t n = send(g_fd, msgs, (size_t)quantity * sizeof(RS485_Message), MSG_NOSIGNAL);
    if (n < 0) return (errno == EPIPE || errno == ECONNRESET) ? ERROR_JACO_CONNECTION : ERROR_SENDPACKET_UNKNOWN;
    if (n != (ssize_t)(quantity * sizeof(RS485_Message))) return ERROR_OPERATION_INCOMPLETED;
    *sent = quantity;
    return NO_ERROR_KINOVA;
}

static int rs485_read(RS485_Message *msgs, int quantity, int *received) {
    *received = 0;
    if (g_fd < 0 || !g_active) return ERROR_NOT_INITIALIZED;
    for (int i = 0; i < quantity; i++) {
        ssize_t n = recv(g_fd, &msgs[i], sizeof(RS485_Message), MSG_DONTWAIT);
        if (n == (ssize_t)sizeof(RS485_Message)) {
            (*received)++;
            continue;
        }
        if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break; /* nothing more yet */
        if (n == 0) return ERROR_JACO_CONNECTION;                       /* the arm went away */
        if (n < 0) return ERROR_JACO_CONNECTION;
        /* a datagram of the wrong size: skip it, as the real layer drops a bad packet */
    }
    return NO_ERROR_KINOVA;
}

static int stub_close(void) {
    if (g_fd >= 0) close(g_fd);
    g_fd = -1;
    g_active = 0;
    return NO_ERROR_KINOVA;
}

/* ---- USB library symbols ---- */
int InitCommunication(void) { return stub_connect(); }
int CloseCommunication(void) { return stub_close(); }
int OpenRS485_Activate(void) { return rs485_activate(); }
int OpenRS485_Write(RS485_Message *PackagesOut, int QtyToSend, int *QtySent) {
    return rs485_write(PackagesOut, QtyToSend, QtySent);
}
int OpenRS485_Read(RS485_Message *PackagesIn, int QuantityWanted, int *ReceivedQtyIn) {
    return rs485_read(PackagesIn, QuantityWanted, ReceivedQtyIn);
}

/* ---- Ethernet library symbols ---- */
int Ethernet_Communication_InitCommunicationEthernet(EthernetCommConfig *config) {
    if (!config) return ERROR_NOT_INITIALIZED;
    g_eth = *config;
    g_eth_seen = 1;
    return stub_connect();
}
int Ethernet_Communication_CloseCommunication(void) { return stub_close(); }
int Ethernet_Communication_OpenRS485_Activate(void) { return rs485_activate(); }
int Ethernet_Communication_OpenRS485_Write(RS485_Message *PackagesOut, int QtyToSend, int *QtySent) {
    return rs485_write(PackagesOut, QtyToSend, QtySent);
}
int Ethernet_Communication_OpenRS485_Read(RS485_Message *PackagesIn, int QuantityWanted, int *ReceivedQtyIn) {
    return rs485_read(PackagesIn, QuantityWanted, ReceivedQtyIn);
}

/* ---- test-only symbols (not in Kinova's library) ---- */
/* Copies the last configuration given to the Ethernet init into *out; returns 0 if there was none. */
int KinovaStub_LastEthernetConfig(EthernetCommConfig *out) {
    if (!g_eth_seen || !out) return 0;
    *out = g_eth;
    return 1;
}
/* sizeof of the two structures as this compiler lays them out, to compare with ctypes. */
int KinovaStub_SizeofMessage(void) { return (int)sizeof(RS485_Message); }
int KinovaStub_SizeofEthernetConfig(void) { return (int)sizeof(EthernetCommConfig); }
/* Fills msg with a known pattern, to check field offsets from the C side. */
void KinovaStub_FillMessage(RS485_Message *msg) {
    msg->Command = -2; /* 0xFFFE */
    msg->SourceAddress = 0x12;
    msg->DestinationAddress = 0x34;
    msg->DataFloat[0] = 1.5f;
    msg->DataLong[1] = 0xA1B2C3D4u;
    msg->DataShort[4] = 0x0102;
    msg->DataShort[5] = 0x0304;
    msg->DataLong[3] = 7u;
}
